// The chained state hash: after every tick, h_k = H(h_{k-1}, state_k) where state_k is
// the full simulation state of every component, fed field by field (doubles by their bit
// patterns). Equal hashes mean bit-identical runs; the replay compares hashes tick by tick.
// FNV-1a 64: not cryptographic (it need not be), allocation-free, a few ns per field.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

namespace keel::kernel {

// p^0 .. p^8 mod 2^64.
constexpr std::array<uint64_t, 9> fnv_prime_powers(uint64_t p) noexcept {
  std::array<uint64_t, 9> r{};
  r[0] = 1;
  for (size_t i = 1; i < r.size(); ++i) r[i] = r[i - 1] * p;
  return r;
}

class StateHasher {
 public:
  static constexpr uint64_t kOffset = 0xcbf29ce484222325ULL;
  static constexpr uint64_t kPrime = 0x100000001b3ULL;

  explicit StateHasher(uint64_t chain = kOffset) noexcept : h_(chain) {}

  void bytes(const void* data, size_t n) noexcept {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= kPrime;
    }
  }
  // Byte by byte, low byte first. A zero byte leaves h ^ 0 = h, so it only multiplies by
  // kPrime, and a run of k zero bytes is one multiplication by kPrime^k (mod 2^64, exact):
  // state is mostly zeros, small counters, enums and round doubles, so this skips most of
  // the serial xor-multiply chain (4 cycles a byte) without changing a single digest.
  void u64(uint64_t v) noexcept {
    if (v == 0) {
      h_ *= kPow[8];
      return;
    }
    const auto low = static_cast<unsigned>(std::countr_zero(v)) / 8U;   // zero bytes below
    const auto high = static_cast<unsigned>(std::countl_zero(v)) / 8U;  // zero bytes above
    if (low != 0) h_ *= kPow[low];
    for (unsigned i = low; i < 8U - high; ++i) {
      h_ ^= (v >> (8U * i)) & 0xffU;
      h_ *= kPrime;
    }
    if (high != 0) h_ *= kPow[high];
  }
  void i64(int64_t v) noexcept { u64(static_cast<uint64_t>(v)); }
  void f64(double v) noexcept { u64(std::bit_cast<uint64_t>(v)); }
  void boolean(bool v) noexcept { u64(v ? 1 : 0); }
  template <typename T>
    requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void value(T v) noexcept {
    if constexpr (std::is_floating_point_v<T>) {
      f64(static_cast<double>(v));
    } else if constexpr (std::is_signed_v<T>) {  // false for enums: they take u64
      i64(static_cast<int64_t>(v));
    } else {
      u64(static_cast<uint64_t>(v));
    }
  }
  template <typename T>
  void values(std::span<const T> vs) noexcept {
    for (const T& v : vs) value(v);
  }
  [[nodiscard]] uint64_t digest() const noexcept { return h_; }

 private:
  static constexpr std::array<uint64_t, 9> kPow = fnv_prime_powers(kPrime);  // kPrime^k mod 2^64
  uint64_t h_;
};

}  // namespace keel::kernel
