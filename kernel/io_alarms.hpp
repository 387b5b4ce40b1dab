// Alarms raised by I/O outside the simulation, shown at once to the crew and instructors
// (master state alarm bit, health topic, status line) but never part of the state hash:
// they come from the disk or the network, not from the inputs, so a replay cannot see them.
// Written by I/O threads (relaxed atomics), read by the kernel thread and the reporters.
#pragma once

#include <atomic>
#include <cstdint>

namespace keel::kernel {

enum IoAlarm : uint32_t {
  kIoAlarmLogWrite = 1u << 0,  // the input log could not be written (disk full, I/O error): latched
  kIoAlarmDisSend = 1u << 1,   // the last DIS datagram could not be sent (set and cleared by the send thread)
};

struct IoAlarms {
  std::atomic<uint32_t> bits{0};
  std::atomic<uint64_t> log_dropped_records{0};  // input-log records lost (ring full or write failed)
  std::atomic<int> log_errno{0};                  // the failed write's errno
  std::atomic<int> dis_send_errno{0};             // the last failed DIS send's errno
  std::atomic<uint64_t> dis_send_failures{0};     // times the DIS send alarm was raised (clear -> set)
  [[nodiscard]] bool has(IoAlarm a) const noexcept { return (bits.load(std::memory_order_relaxed) & a) != 0; }
};

}  // namespace keel::kernel
