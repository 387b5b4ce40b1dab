// Big-endian, bounds-checked cursors over caller-owned bytes (DIS is big-endian on the
// wire, IEEE 1278.1 §5). No allocation, no exceptions: an overrun sets a sticky failure
// flag and further reads return zeros / further writes do nothing, so a codec checks
// ok() once at the end. Floats are moved by their IEEE-754 bit patterns (std::bit_cast).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace keel::net::dis {

// Host <-> big-endian for the fixed-width fields: one load or store and one byte swap each
// (a byte-at-a-time loop through uint8_t stores may alias the cursor and reloads it per byte).
namespace wire_detail {
inline uint16_t be(uint16_t v) noexcept {
  if constexpr (std::endian::native == std::endian::little) return __builtin_bswap16(v);
  return v;
}
inline uint32_t be(uint32_t v) noexcept {
  if constexpr (std::endian::native == std::endian::little) return __builtin_bswap32(v);
  return v;
}
inline uint64_t be(uint64_t v) noexcept {
  if constexpr (std::endian::native == std::endian::little) return __builtin_bswap64(v);
  return v;
}
}  // namespace wire_detail

class Writer {
 public:
  explicit Writer(std::span<uint8_t> out) noexcept : p_(out.data()), cap_(out.size()) {}

  void u8(uint8_t v) noexcept {
    if (room(1)) p_[pos_++] = v;
  }
  void u16(uint16_t v) noexcept { put(wire_detail::be(v)); }
  void u32(uint32_t v) noexcept { put(wire_detail::be(v)); }
  void u64(uint64_t v) noexcept { put(wire_detail::be(v)); }
  void f32(float v) noexcept { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) noexcept { u64(std::bit_cast<uint64_t>(v)); }
  void zeros(size_t n) noexcept {
    if (!room(n)) return;
    std::memset(p_ + pos_, 0, n);
    pos_ += n;
  }
  void bytes(const uint8_t* src, size_t n) noexcept {
    if (!room(n)) return;
    if (n) std::memcpy(p_ + pos_, src, n);
    pos_ += n;
  }
  // Overwrites a u16 already written at `at` (the header length, once the size is known).
  void patch_u16(size_t at, uint16_t v) noexcept {
    if (at + 2 > pos_) {
      ok_ = false;
      return;
    }
    p_[at] = static_cast<uint8_t>(v >> 8);
    p_[at + 1] = static_cast<uint8_t>(v);
  }
  [[nodiscard]] size_t pos() const noexcept { return pos_; }
  [[nodiscard]] bool ok() const noexcept { return ok_; }

 private:
  bool room(size_t n) noexcept {
    if (!ok_ || cap_ - pos_ < n) {
      ok_ = false;
      return false;
    }
    return true;
  }
  template <typename T>
  void put(T be_value) noexcept {
    const size_t at = pos_;
    if (!ok_ || cap_ - at < sizeof(T)) {
      ok_ = false;
      return;
    }
    pos_ = at + sizeof(T);
    std::memcpy(p_ + at, &be_value, sizeof(T));
  }
  uint8_t* p_;
  size_t cap_;
  size_t pos_ = 0;
  bool ok_ = true;
};

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> in) noexcept : p_(in.data()), size_(in.size()) {}

  uint8_t u8() noexcept { return room(1) ? p_[pos_++] : 0; }
  uint16_t u16() noexcept { return wire_detail::be(get<uint16_t>()); }
  uint32_t u32() noexcept { return wire_detail::be(get<uint32_t>()); }
  uint64_t u64() noexcept { return wire_detail::be(get<uint64_t>()); }
  float f32() noexcept { return std::bit_cast<float>(u32()); }
  double f64() noexcept { return std::bit_cast<double>(u64()); }
  void skip(size_t n) noexcept {
    if (room(n)) pos_ += n;
  }
  void bytes(uint8_t* dst, size_t n) noexcept {
    if (!room(n)) return;
    if (n) std::memcpy(dst, p_ + pos_, n);
    pos_ += n;
  }
  [[nodiscard]] std::span<const uint8_t> view(size_t n) noexcept {
    if (!room(n)) return {};
    std::span<const uint8_t> s(p_ + pos_, n);
    pos_ += n;
    return s;
  }
  [[nodiscard]] size_t pos() const noexcept { return pos_; }
  [[nodiscard]] size_t remaining() const noexcept { return size_ - pos_; }
  [[nodiscard]] bool ok() const noexcept { return ok_; }

 private:
  bool room(size_t n) noexcept {
    if (!ok_ || size_ - pos_ < n) {
      ok_ = false;
      return false;
    }
    return true;
  }
  template <typename T>
  T get() noexcept {
    const size_t at = pos_;
    if (!ok_ || size_ - at < sizeof(T)) {
      ok_ = false;
      return 0;
    }
    pos_ = at + sizeof(T);
    T v;
    std::memcpy(&v, p_ + at, sizeof(T));
    return v;
  }
  const uint8_t* p_;
  size_t size_;
  size_t pos_ = 0;
  bool ok_ = true;
};

// Unchecked cursors for a fixed layout whose size the codec checked once up front (the
// Entity State PDU, the hot one: make bench dis_es_*). Same byte order and float handling
// as Writer/Reader; the pointer lives in a register, so no store reloads it.
class RawWriter {
 public:
  explicit RawWriter(uint8_t* p) noexcept : p_(p) {}
  void u8(uint8_t v) noexcept { *p_++ = v; }
  void u16(uint16_t v) noexcept { put(wire_detail::be(v)); }
  void u32(uint32_t v) noexcept { put(wire_detail::be(v)); }
  void u64(uint64_t v) noexcept { put(wire_detail::be(v)); }
  void f32(float v) noexcept { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) noexcept { u64(std::bit_cast<uint64_t>(v)); }
  void bytes(const uint8_t* src, size_t n) noexcept {
    if (n) std::memcpy(p_, src, n);
    p_ += n;
  }
  void zeros(size_t n) noexcept {
    if (n) std::memset(p_, 0, n);
    p_ += n;
  }
  [[nodiscard]] const uint8_t* at() const noexcept { return p_; }

 private:
  template <typename T>
  void put(T be_value) noexcept {
    std::memcpy(p_, &be_value, sizeof(T));
    p_ += sizeof(T);
  }
  uint8_t* p_;
};

class RawReader {
 public:
  explicit RawReader(const uint8_t* p) noexcept : p_(p) {}
  uint8_t u8() noexcept { return *p_++; }
  uint16_t u16() noexcept { return wire_detail::be(get<uint16_t>()); }
  uint32_t u32() noexcept { return wire_detail::be(get<uint32_t>()); }
  uint64_t u64() noexcept { return wire_detail::be(get<uint64_t>()); }
  float f32() noexcept { return std::bit_cast<float>(u32()); }
  double f64() noexcept { return std::bit_cast<double>(u64()); }
  void bytes(uint8_t* dst, size_t n) noexcept {
    if (n) std::memcpy(dst, p_, n);
    p_ += n;
  }
  [[nodiscard]] const uint8_t* at() const noexcept { return p_; }

 private:
  template <typename T>
  T get() noexcept {
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  const uint8_t* p_;
};

}  // namespace keel::net::dis
