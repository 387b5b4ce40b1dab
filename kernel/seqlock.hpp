// Storage for a seqlock's payload: a trivially copyable T kept in relaxed atomic 64-bit
// words. A seqlock reader may copy the payload while the writer overwrites it and then
// discards the torn copy; with plain memcpy that overlap is a data race (undefined
// behaviour, and ThreadSanitizer reports it). Relaxed atomic words make the overlap
// defined, compile to plain moves on x86-64 and ARMv8, and pair with the sequence
// counter's fences as in Boehm, "Can seqlocks get along with programming language memory
// models?" (MSPC 2012): writer seq odd (relaxed), release fence, payload stores, seq even
// (release); reader seq (acquire), payload loads, acquire fence, seq again (relaxed).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace keel::kernel {

template <typename T>
class SeqlockCell {
  static_assert(std::is_trivially_copyable_v<T>, "seqlock payloads are copied by value");
  static_assert(std::atomic<uint64_t>::is_always_lock_free);

 public:
  static constexpr size_t kWords = (sizeof(T) + 7) / 8;
  using Raw = std::array<uint64_t, kWords>;

  // Word by word straight from the object (no intermediate copy of the whole payload: the
  // master state is a few kilobytes, stored every tick); the last word zero-padded.
  void store(const T& v) noexcept {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    for (size_t i = 0; i + 1 < kWords; ++i) {
      uint64_t w;
      std::memcpy(&w, p + 8 * i, 8);
      words_[i].store(w, std::memory_order_relaxed);
    }
    uint64_t last = 0;
    std::memcpy(&last, p + 8 * (kWords - 1), sizeof(T) - 8 * (kWords - 1));
    words_[kWords - 1].store(last, std::memory_order_relaxed);
  }
  // The words as they are now (possibly torn: the caller's sequence check decides).
  void load(Raw& raw) const noexcept {
    for (size_t i = 0; i < kWords; ++i) raw[i] = words_[i].load(std::memory_order_relaxed);
  }
  static void decode(const Raw& raw, T& out) noexcept {
    std::memcpy(static_cast<void*>(&out), raw.data(), sizeof(T));  // trivially copyable
  }

 private:
  std::array<std::atomic<uint64_t>, kWords> words_{};
};

}  // namespace keel::kernel
