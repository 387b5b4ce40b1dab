// StateHasher: the zero-byte shortcut in u64() gives exactly the FNV-1a 64 digest of the
// same bytes fed one by one (the replay and every recorded state hash depend on it).
#include <CppUTest/TestHarness.h>

#include <array>
#include <bit>
#include <cstdint>
#include <limits>

#include "kernel/state_hash.hpp"

using keel::kernel::StateHasher;

namespace {

// The definition: FNV-1a 64 over the eight bytes of v, low byte first.
uint64_t reference(uint64_t h, uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    h ^= (v >> (8 * i)) & 0xffU;
    h *= StateHasher::kPrime;
  }
  return h;
}

uint64_t splitmix(uint64_t& s) {
  uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

TEST_GROUP(StateHasher){};

TEST(StateHasher, EveryZeroBytePatternGivesTheByteByByteDigest) {
  // All 256 patterns of zero and non-zero bytes, each with random non-zero byte values,
  // chained so that a wrong step anywhere shows in the final digest.
  uint64_t seed = 42;
  StateHasher h;
  uint64_t ref = StateHasher::kOffset;
  for (unsigned mask = 0; mask < 256; ++mask) {
    for (int rep = 0; rep < 4; ++rep) {
      uint64_t v = 0;
      for (unsigned b = 0; b < 8; ++b) {
        if ((mask >> b) & 1U) v |= ((splitmix(seed) % 255U) + 1U) << (8U * b);
      }
      h.u64(v);
      ref = reference(ref, v);
      UNSIGNED_LONGLONGS_EQUAL(ref, h.digest());
    }
  }
}

TEST(StateHasher, TypedFieldsGiveTheByteByByteDigest) {
  const std::array<double, 9> doubles{0.0, -0.0, 1.0, 50.0, -45.1232, 1e-300, 3.141592653589793,
                                      std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::denorm_min()};
  const std::array<int64_t, 6> ints{0, 1, -1, 255, 256, std::numeric_limits<int64_t>::min()};
  StateHasher h(0x1234);
  uint64_t ref = 0x1234;
  for (double d : doubles) {
    h.f64(d);
    ref = reference(ref, std::bit_cast<uint64_t>(d));
  }
  for (int64_t i : ints) {
    h.i64(i);
    ref = reference(ref, static_cast<uint64_t>(i));
  }
  h.boolean(true);
  ref = reference(ref, 1);
  h.boolean(false);
  ref = reference(ref, 0);
  UNSIGNED_LONGLONGS_EQUAL(ref, h.digest());
}

TEST(StateHasher, KnownDigestOfEightZeroBytes) {
  // FNV-1a 64 of eight zero bytes: offset * prime^8 (mod 2^64), computed the long way.
  uint64_t want = StateHasher::kOffset;
  for (int i = 0; i < 8; ++i) want *= StateHasher::kPrime;
  StateHasher h;
  h.u64(0);
  UNSIGNED_LONGLONGS_EQUAL(want, h.digest());
  CHECK(want != StateHasher::kOffset);
}
