// Counting and reporting bad input. Every refusal (a bad MAC, a truncated PDU, an unknown
// CAN id, a field outside the sender's authority) is counted by reason and reported as a
// fixed-size event: the kernel thread never formats text. A non-RT thread drains the
// events and prints them, throttled (tools print the first few per reason, then totals).
//
// Reasons are registered by name during configure ("crew.bad_mac", "dis.truncated"); the
// summary's `rejected` object is reason -> count. Counts are part of the state hash: they
// follow from the inputs alone, so a replay reproduces them.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "kernel/spsc_ring.hpp"
#include "kernel/state_hash.hpp"

namespace keel::kernel {

using ReasonId = uint16_t;

struct Event {
  uint64_t tick = 0;
  ReasonId reason = 0;
  uint32_t subject = 0;         // what: a CAN id, a station id, a PDU type...
  std::array<char, 64> detail{};  // where/why, copied from a string literal, NUL-terminated
};

class Rejections {
 public:
  static constexpr size_t kMaxReasons = 128;

  // Configure phase: the id for `name` (registering it on first use). Names must be
  // string literals or otherwise outlive this object.
  ReasonId reason(std::string_view name);

  // Run phase: count one refusal and queue an event. Never blocks or allocates.
  void count(ReasonId id, uint64_t tick, uint32_t subject, std::string_view detail) noexcept;

  [[nodiscard]] uint64_t count_of(ReasonId id) const noexcept { return counts_[id]; }
  // Count of a reason by name (0 when never registered). For tests and summaries.
  [[nodiscard]] uint64_t count_of(std::string_view name) const noexcept;
  [[nodiscard]] uint64_t total() const noexcept;
  [[nodiscard]] size_t size() const noexcept { return size_; }
  [[nodiscard]] std::string_view name(ReasonId id) const noexcept { return names_[id]; }

  // Non-RT side: take the next queued event.
  bool next_event(Event& out) noexcept { return events_.pop(out); }
  [[nodiscard]] uint64_t events_dropped() const noexcept {
    return events_dropped_.load(std::memory_order_relaxed);
  }

  void hash_state(StateHasher& h) const noexcept {
    for (size_t i = 0; i < size_; ++i) h.u64(counts_[i]);
  }

 private:
  std::array<std::string_view, kMaxReasons> names_{};
  std::array<uint64_t, kMaxReasons> counts_{};
  size_t size_ = 0;
  SpscRing<Event, 1024> events_;
  std::atomic<uint64_t> events_dropped_{0};
};

// "file or place: what" formatting of an event, for the non-RT printer.
std::string format_event(const Rejections& r, const Event& e);

}  // namespace keel::kernel
