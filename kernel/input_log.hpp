// The input log: every input a tick consumed, with its tick number, plus each tick's state
// hash, in a versioned binary file. `keel replay LOG` re-runs the ticks on the simulated
// clock from this file alone (its header carries the effective configuration text), and
// checks the state hash after every tick.
//
// Format (version 1, little-endian; docs/input-log.md):
//   header : "KEELLOG\0" u32 version u32 config_bytes, config text (TOML)
//   record : u8 type u8 kind u8 channel u8 0, u32 size, u64 tick, i64 rx_time_ns, payload
//     type 1 input      payload: the raw input bytes
//     type 2 tick end   payload: u64 state_hash, i64 sim_time_ns
//     type 3 end of log payload: u64 ticks, u64 final state_hash, u64 dropped_records
//
// Writing: the kernel thread copies records into a byte ring; a writer thread moves them
// to the file, whole records at a time. On a real-time run a full ring drops the record and
// counts it (the replay then reports the log incomplete); on a simulated clock the kernel
// waits instead. A write the disk refuses (full disk, I/O error) raises kIoAlarmLogWrite at
// once (kernel/io_alarms.hpp: status line, health, master state); from then on every record
// is dropped and counted (those in the failed write too), and the kernel never waits for
// the disk: it keeps its deadline.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "kernel/input.hpp"
#include "kernel/io_alarms.hpp"
#include "kernel/kernel.hpp"

namespace keel::kernel {

inline constexpr uint32_t kInputLogVersion = 1;

enum class LogRecordType : uint8_t { kInput = 1, kTickEnd = 2, kEnd = 3 };

class InputLogWriter final : public TickRecorder {
 public:
  // Configure phase: opens `path` and writes the header. nullptr and `error` on failure.
  // `alarms` (optional, outliving the writer) receives kIoAlarmLogWrite and the drop count.
  static std::unique_ptr<InputLogWriter> open(const std::string& path, const std::string& config_text,
                                              bool wait_when_full, std::string& error,
                                              IoAlarms* alarms = nullptr);
  ~InputLogWriter() override;
  InputLogWriter(const InputLogWriter&) = delete;
  InputLogWriter& operator=(const InputLogWriter&) = delete;

  void on_inputs(const InputBatch& batch) noexcept override;
  void on_tick_end(uint64_t tick, int64_t sim_time_ns, uint64_t state_hash) noexcept override;

  // After the run: writes the end record, flushes, joins the writer thread.
  // Returns false (and `error`) when the file could not be written completely.
  bool close(uint64_t ticks, uint64_t final_hash, std::string& error);
  [[nodiscard]] uint64_t dropped_records() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }
  // True once a write failed (the disk refused it); errno of that write.
  [[nodiscard]] bool write_failed() const noexcept { return io_failed_.load(std::memory_order_relaxed); }
  [[nodiscard]] int write_errno() const noexcept { return io_errno_.load(std::memory_order_relaxed); }

 private:
  InputLogWriter() = default;
  void append(LogRecordType type, const InputHeader& h, const uint8_t* payload,
              size_t size) noexcept;
  void writer_loop();
  void count_dropped(uint64_t n) noexcept;
  void write_out(const uint8_t* p, size_t n, uint64_t records) noexcept;

  static constexpr size_t kRingBytes = 32u << 20;
  std::unique_ptr<uint8_t[]> ring_;
  std::atomic<uint64_t> head_{0};  // bytes written by the kernel thread
  std::atomic<uint64_t> tail_{0};  // bytes consumed by the writer thread
  std::atomic<bool> closing_{false};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<bool> io_failed_{false};
  std::atomic<int> io_errno_{0};
  IoAlarms* alarms_ = nullptr;
  std::vector<uint8_t> out_;  // the writer thread's batch of whole records
  bool wait_when_full_ = false;
  FILE* file_ = nullptr;
  std::thread writer_;
};

struct LogRecord {
  LogRecordType type;
  InputHeader header;
  std::vector<uint8_t> payload;
};

// A whole log read into memory (configure phase of a replay).
struct InputLog {
  uint32_t version = 0;
  std::string config_text;
  std::vector<LogRecord> records;
  // From the end record, when present.
  bool complete = false;
  uint64_t ticks = 0;
  uint64_t final_hash = 0;
  uint64_t dropped_records = 0;
  // A log cut short (kill -9, power loss, full disk): where and why it ends (empty when it
  // ends with its end record). The complete records before that point are replayed.
  std::string end_note;
  uint64_t end_offset = 0;  // file offset of the first byte not replayed (0: none)
  // Tick-end hashes by tick index.
  std::vector<uint64_t> tick_hashes;
};

// Reads and validates a log. nullopt and `error` ("file: offset N: what") when malformed.
// A log whose last record is cut short is not malformed: the complete records are kept,
// complete stays false and end_note says where and why it ends. Refuses anything but a
// regular file and files over kMaxInputLogBytes (the replay holds the log in memory).
inline constexpr uint64_t kMaxInputLogBytes = 4ull << 30;
std::optional<InputLog> read_input_log(const std::string& path, std::string& error);

// Feeds the logged inputs back, tick by tick, in their logged order.
class ReplaySource final : public InputSource {
 public:
  explicit ReplaySource(const InputLog& log);
  void poll(uint64_t tick, int64_t sim_time_ns, InputBatch& batch) noexcept override;
  [[nodiscard]] bool exhausted() const noexcept override;

 private:
  const InputLog& log_;
  size_t next_ = 0;
  uint64_t last_tick_;
  uint64_t next_tick_ = 0;  // the tick after the last one polled
};

// Compares the replay's state hash with the logged one after every tick.
class ReplayVerifier final : public TickRecorder {
 public:
  explicit ReplayVerifier(const InputLog& log) : log_(log) {}
  void on_inputs(const InputBatch&) noexcept override {}
  void on_tick_end(uint64_t tick, int64_t sim_time_ns, uint64_t state_hash) noexcept override;
  [[nodiscard]] bool diverged() const noexcept { return diverged_; }
  [[nodiscard]] uint64_t first_divergent_tick() const noexcept { return first_bad_tick_; }
  [[nodiscard]] uint64_t checked_ticks() const noexcept { return checked_; }
  [[nodiscard]] const InputLog& log() const noexcept { return log_; }

 private:
  const InputLog& log_;
  bool diverged_ = false;
  uint64_t first_bad_tick_ = 0;
  uint64_t checked_ = 0;
};

}  // namespace keel::kernel
