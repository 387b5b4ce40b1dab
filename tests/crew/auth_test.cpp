// Authentication: full and CAN-classic verification, freshness and the resynchronisation
// rule, refusal reasons, key files, and the allocation-free verify path.
#include <CppUTest/TestHarness.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "kernel/alloc_counter.hpp"
#include "config/key_file.hpp"
#include "config/toml_reader.hpp"
#include "kernel/crew/auth.hpp"
#include "tests/crew/crew_test_support.hpp"

using namespace keel::kernel::crew;
using keel::config::read_key_file;
using keel::config::write_key_file;

TEST_GROUP(CrewAuth) {
  std::vector<StationKey> keys;
  Authenticator auth;
  Signer s1, s2;
  std::string err;
  const std::array<uint8_t, 5> payload{1, 2, 3, 4, 5};
  void setup() override {
    keys = test_keys({1, 2, 7});
    CHECK_TRUE_TEXT(auth.configure(keys, false, err), err.c_str());
    CHECK_TRUE(s1.configure(1, keys[0].key, err));
    CHECK_TRUE(s2.configure(2, keys[1].key, err));
  }
  AuthResult full(Signer& s, uint64_t counter, uint8_t role = 0, uint32_t data_id = 0x123) {
    MacTag t{};
    CHECK_TRUE(s.mac_full(role, data_id, counter, payload, t));
    return auth.verify_full({s.station(), role, data_id, counter}, payload, t);
  }
};

TEST(CrewAuth, FullAcceptsAuthenticAndNewer) {
  CHECK(full(s1, 1) == AuthResult::kOk);
  CHECK(full(s1, 5) == AuthResult::kOk);
  UNSIGNED_LONGS_EQUAL(5, auth.last_counter(1));
}

TEST(CrewAuth, FullRefusesReplayAndReorder) {
  CHECK(full(s1, 3) == AuthResult::kOk);
  CHECK(full(s1, 3) == AuthResult::kReplay);  // the same frame again
  CHECK(full(s1, 2) == AuthResult::kReplay);  // an older one arriving late
  UNSIGNED_LONGS_EQUAL(3, auth.last_counter(1));
}

TEST(CrewAuth, FullRefusesForgedMac) {
  MacTag t{};
  CHECK_TRUE(s1.mac_full(0, 0x123, 1, payload, t));
  t[15] ^= 0x01;  // one bit of the tag
  CHECK(auth.verify_full({1, 0, 0x123, 1}, payload, t) == AuthResult::kBadMac);
  CHECK_TRUE(s1.mac_full(0, 0x123, 1, payload, t));
  CHECK(auth.verify_full({1, 1, 0x123, 1}, payload, t) == AuthResult::kBadMac);  // role relabelled
  CHECK(auth.verify_full({1, 0, 0x124, 1}, payload, t) == AuthResult::kBadMac);  // other data id
  CHECK(auth.verify_full({1, 0, 0x123, 2}, payload, t) == AuthResult::kBadMac);  // counter changed
  const std::array<uint8_t, 5> other{1, 2, 3, 4, 6};
  CHECK(auth.verify_full({1, 0, 0x123, 1}, other, t) == AuthResult::kBadMac);  // payload changed
  UNSIGNED_LONGS_EQUAL(0, auth.last_counter(1));  // nothing accepted
}

TEST(CrewAuth, OtherStationsKeyDoesNotVerify) {
  MacTag t{};
  CHECK_TRUE(s2.mac_full(0, 0x123, 1, payload, t));
  CHECK(auth.verify_full({1, 0, 0x123, 1}, payload, t) == AuthResult::kBadMac);
}

TEST(CrewAuth, UnknownStationRefused) {
  MacTag t{};
  CHECK(auth.verify_full({9, 0, 0x123, 1}, payload, t) == AuthResult::kUnknownStation);
  CHECK(auth.verify_classic(9, 0, 0x123, 1, {}, payload, t).result == AuthResult::kUnknownStation);
  CHECK(auth.verify_full({0, 0, 0x123, 1}, payload, t) == AuthResult::kUnknownStation);
}

TEST(CrewAuth, ConfigureRefusesReservedAndDuplicateIds) {
  Authenticator a;
  auto k = test_keys({3, 3});
  CHECK_FALSE(a.configure(k, false, err));
  STRCMP_CONTAINS("listed twice", err.c_str());
  k = test_keys({0});
  CHECK_FALSE(a.configure(k, false, err));
  STRCMP_CONTAINS("reserved", err.c_str());
}

TEST(CrewAuth, ReconstructCounterRule) {
  // 8 fresh bits: M = 256.
  UNSIGNED_LONGS_EQUAL(1, reconstruct_counter(0, 1, 8));
  UNSIGNED_LONGS_EQUAL(256, reconstruct_counter(0, 0, 8));        // same low bits as last: next epoch
  UNSIGNED_LONGS_EQUAL(0x1FF + 0x2, reconstruct_counter(0x1FF, 0x01, 8));  // wraps into the next epoch
  UNSIGNED_LONGS_EQUAL(0x1F0, reconstruct_counter(0x1E0, 0xF0, 8));
  UNSIGNED_LONGS_EQUAL(0x2E0, reconstruct_counter(0x1F0, 0xE0, 8));  // older low bits: next epoch
}

namespace {
struct ClassicFrame {
  uint64_t fresh = 0;
  std::array<uint8_t, 16> mac{};
};
ClassicFrame classic(Signer& s, uint64_t counter, const ClassicLayout& l, std::span<const uint8_t> p) {
  ClassicFrame f;
  CHECK_TRUE(s.mac_classic(0, 0x120, counter, l, p, f.fresh, f.mac));
  return f;
}
}  // namespace

TEST(CrewAuth, ClassicAcceptsInWindowAndWrapsEpochs) {
  const ClassicLayout l{4, 24, 8};  // 4 fresh bits (M = 16), 24-bit MAC, window 8
  for (uint64_t c = 1; c <= 40; ++c) {  // crosses two epoch boundaries
    auto f = classic(s1, c, l, payload);
    auto v = auth.verify_classic(1, 0, 0x120, f.fresh, l, payload, f.mac);
    CHECK(v.result == AuthResult::kOk);
    UNSIGNED_LONGS_EQUAL(c, v.counter);
  }
  // A gap of 7 lost frames (within the window of 8) resynchronises by itself.
  auto f = classic(s1, 48, l, payload);
  auto v = auth.verify_classic(1, 0, 0x120, f.fresh, l, payload, f.mac);
  CHECK(v.result == AuthResult::kOk);
  UNSIGNED_LONGS_EQUAL(48, v.counter);
}

TEST(CrewAuth, ClassicReplayClassifiedAsReplay) {
  const ClassicLayout l{4, 24, 8};
  auto f1 = classic(s1, 1, l, payload);
  auto f2 = classic(s1, 2, l, payload);
  CHECK(auth.verify_classic(1, 0, 0x120, f1.fresh, l, payload, f1.mac).result == AuthResult::kOk);
  CHECK(auth.verify_classic(1, 0, 0x120, f2.fresh, l, payload, f2.mac).result == AuthResult::kOk);
  CHECK(auth.verify_classic(1, 0, 0x120, f2.fresh, l, payload, f2.mac).result == AuthResult::kReplay);
  CHECK(auth.verify_classic(1, 0, 0x120, f1.fresh, l, payload, f1.mac).result == AuthResult::kReplay);
  UNSIGNED_LONGS_EQUAL(2, auth.last_counter(1));
}

TEST(CrewAuth, ClassicForgedMacAndOutOfWindow) {
  const ClassicLayout l{4, 24, 8};
  auto f = classic(s1, 1, l, payload);
  f.mac[2] ^= 0x80;
  CHECK(auth.verify_classic(1, 0, 0x120, f.fresh, l, payload, f.mac).result == AuthResult::kBadMac);
  // Authentic but 12 ahead of the last accepted (0) with a window of 8: out of window.
  f = classic(s1, 12, l, payload);
  CHECK(auth.verify_classic(1, 0, 0x120, f.fresh, l, payload, f.mac).result == AuthResult::kOutOfWindow);
  // A wide-freshness classic frame (32 bits) resynchronises the station...
  const ClassicLayout sync{32, 32, 0x7FFFFFFF};
  f = classic(s1, 1000, sync, payload);
  CHECK(auth.verify_classic(1, 0, 0x120, f.fresh, sync, payload, f.mac).result == AuthResult::kOk);
  // ... after which narrow frames continue from 1000.
  f = classic(s1, 1001, l, payload);
  auto v = auth.verify_classic(1, 0, 0x120, f.fresh, l, payload, f.mac);
  CHECK(v.result == AuthResult::kOk);
  UNSIGNED_LONGS_EQUAL(1001, v.counter);
}

TEST(CrewAuth, ClassicNonByteMacBits) {
  const ClassicLayout l{6, 28, 16};
  auto f = classic(s1, 1, l, payload);
  UNSIGNED_LONGS_EQUAL(0, f.mac[3] & 0x0F);  // unused low bits zero
  f.mac[3] |= 0x01;  // unused bit: ignored
  CHECK(auth.verify_classic(1, 0, 0x120, f.fresh, l, payload, f.mac).result == AuthResult::kOk);
  f = classic(s1, 2, l, payload);
  f.mac[3] ^= 0x10;  // the 28th bit
  CHECK(auth.verify_classic(1, 0, 0x120, f.fresh, l, payload, f.mac).result == AuthResult::kBadMac);
}

TEST(CrewAuth, ClassicRefusesShortMacLayouts) {
  const ClassicLayout l{4, 16, 8};  // 16-bit MAC: below the 24-bit minimum
  CHECK_FALSE(valid(l));
  std::array<uint8_t, 16> mac{};
  CHECK(auth.verify_classic(1, 0, 0x120, 1, l, payload, mac).result == AuthResult::kBadLayout);
  CHECK_FALSE(valid(ClassicLayout{4, 24, 16}));  // window must be < 2^fresh_bits
}

TEST(CrewAuth, BenchModeSkipsMacButKeepsFreshness) {
  Authenticator bench;
  CHECK_TRUE(bench.configure(keys, true, err));
  CHECK_TRUE(bench.bench_mode());
  MacTag junk{};
  CHECK(bench.verify_full({1, 0, 0x1, 1}, payload, junk) == AuthResult::kOk);
  CHECK(bench.verify_full({1, 0, 0x1, 1}, payload, junk) == AuthResult::kReplay);
  CHECK(bench.verify_full({42, 0, 0x1, 1}, payload, junk) == AuthResult::kOk);  // keyless station
}

TEST(CrewAuth, VerifyPathDoesNotAllocate) {
  const ClassicLayout l{8, 24, 64};
  std::vector<ClassicFrame> frames;
  std::vector<MacTag> tags;
  for (uint64_t c = 1; c <= 2000; ++c) frames.push_back(classic(s1, c, l, payload));
  for (uint64_t c = 1; c <= 2000; ++c) {
    MacTag t{};
    CHECK_TRUE(s2.mac_full(1, 0x7, c, payload, t));
    tags.push_back(t);
  }
  const auto before = keel::alloc::this_thread();
  int ok = 0;
  for (uint64_t c = 1; c <= 2000; ++c) {
    ok += auth.verify_classic(1, 0, 0x120, frames[c - 1].fresh, l, payload, frames[c - 1].mac).result == AuthResult::kOk;
    ok += auth.verify_full({2, 1, 0x7, c}, payload, tags[c - 1]) == AuthResult::kOk;
    ok += auth.verify_full({2, 1, 0x7, c}, payload, tags[c - 1]) == AuthResult::kReplay;  // and refusals
  }
  const auto d = keel::alloc::delta(before);
  LONGS_EQUAL(6000, ok);
  UNSIGNED_LONGS_EQUAL(0, d.allocs);
  UNSIGNED_LONGS_EQUAL(0, d.frees);
}

TEST_GROUP(CrewKeyFile) {
  TempDir dir;
  std::string err;
};

TEST(CrewKeyFile, WriteThenReadRoundTrips) {
  auto keys = test_keys({1, 2, 30});
  const std::string p = dir.path + "/keys.toml";
  CHECK_TRUE_TEXT(write_key_file(p, keys, err), err.c_str());
  struct stat st{};
  CHECK_EQUAL(0, ::stat(p.c_str(), &st));
  UNSIGNED_LONGS_EQUAL(0600, st.st_mode & 0777);
  std::vector<StationKey> back;
  CHECK_TRUE_TEXT(read_key_file(p, back, err), err.c_str());
  LONGS_EQUAL(3, back.size());
  for (size_t i = 0; i < 3; ++i) {
    LONGS_EQUAL(keys[i].id, back[i].id);
    STRCMP_EQUAL(keys[i].name.c_str(), back[i].name.c_str());
    CHECK(keys[i].key == back[i].key);
  }
}

TEST(CrewKeyFile, RefusesGroupReadableFile) {
  const std::string p = dir.path + "/keys.toml";
  CHECK_TRUE(write_key_file(p, test_keys({1}), err));
  CHECK_EQUAL(0, ::chmod(p.c_str(), 0644));
  std::vector<StationKey> back;
  CHECK_FALSE(read_key_file(p, back, err));
  STRCMP_CONTAINS("permissions 0644", err.c_str());
}

TEST(CrewKeyFile, ErrorsNameFileLineAndKey) {
  const std::string p = dir.path + "/bad.toml";
  {
    std::ofstream f(p);
    f << "format = \"keel-crew-keys-1\"\n[[station]]\nid = 1\nkey = \"00112233\"\n"
         "[[station]]\nid = 1\nkey = \"00112233445566778899aabbccddeeff\"\ncolour = 3\n";
  }
  CHECK_EQUAL(0, ::chmod(p.c_str(), 0600));
  std::vector<StationKey> back;
  CHECK_FALSE(read_key_file(p, back, err));
  STRCMP_CONTAINS("bad.toml:4", err.c_str());
  STRCMP_CONTAINS("32 hex digits", err.c_str());
  STRCMP_CONTAINS("listed twice", err.c_str());
  STRCMP_CONTAINS("colour", err.c_str());
}

// Issue 15 item 13: what the loader refuses (weak, shared or no keys) is never written.
TEST(CrewKeyFile, WriterRefusesWeakSharedAndEmpty) {
  const std::string p = dir.path + "/w.toml";
  CHECK_FALSE(write_key_file(p, {}, err));
  STRCMP_CONTAINS("no station", err.c_str());
  auto keys = test_keys({1, 2});
  keys[0].key.fill(0);
  CHECK_FALSE(write_key_file(p, keys, err));
  STRCMP_CONTAINS("weak key", err.c_str());
  keys = test_keys({1, 2});
  keys[1].key = keys[0].key;
  CHECK_FALSE(write_key_file(p, keys, err));
  STRCMP_CONTAINS("share a key", err.c_str());
  keys = test_keys({1, 2});
  keys[1].id = 1;
  CHECK_FALSE(write_key_file(p, keys, err));
  STRCMP_CONTAINS("listed twice", err.c_str());
  CHECK_FALSE(keel::config::read_file(p).has_value());  // nothing written
  Key k{};
  CHECK_TRUE(keel::config::weak_key(k));
  k.fill(0xA5);
  CHECK_TRUE(keel::config::weak_key(k));
  k[15] = 0xA4;
  CHECK_FALSE(keel::config::weak_key(k));
}

TEST(CrewKeyFile, MissingFileSaysHowToCreateOne) {
  std::vector<StationKey> back;
  CHECK_FALSE(read_key_file(dir.path + "/none.toml", back, err));
  STRCMP_CONTAINS("keel keygen", err.c_str());
}
