#include "kernel/input_log.hpp"

#include "kernel/le_bytes.hpp"
#include "io/regular_file.hpp"
#include "kernel/thread_name.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <system_error>

namespace keel::kernel {
namespace {

constexpr char kMagic[8] = {'K', 'E', 'E', 'L', 'L', 'O', 'G', '\0'};
constexpr size_t kRecordHeaderBytes = 24;
constexpr size_t kOutBytes = 64u << 10;  // the writer's batch

using le::get_u32;
using le::get_u64;
using le::put_u32;
using le::put_u64;

}  // namespace

std::unique_ptr<InputLogWriter> InputLogWriter::open(const std::string& path,
                                                     const std::string& config_text,
                                                     bool wait_when_full, std::string& error,
                                                     IoAlarms* alarms) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    error = path + ": cannot open for writing: " + std::generic_category().message(errno);
    return nullptr;
  }
  uint8_t hdr[16];
  std::memcpy(hdr, kMagic, 8);
  put_u32(hdr + 8, kInputLogVersion);
  put_u32(hdr + 12, static_cast<uint32_t>(config_text.size()));
  if (std::fwrite(hdr, 1, sizeof hdr, f) != sizeof hdr ||
      std::fwrite(config_text.data(), 1, config_text.size(), f) != config_text.size() || std::fflush(f) != 0) {
    error = path + ": cannot write header: " + std::generic_category().message(errno);
    std::fclose(f);
    return nullptr;
  }
  std::unique_ptr<InputLogWriter> w(new InputLogWriter());
  w->file_ = f;
  w->alarms_ = alarms;
  w->out_.reserve(kOutBytes);
  w->wait_when_full_ = wait_when_full;
  w->ring_ = std::make_unique<uint8_t[]>(kRingBytes);
  std::memset(w->ring_.get(), 0, kRingBytes);  // touch the pages now, not in the loop
  w->writer_ = std::thread([p = w.get()] {
    name_this_thread("keel-log");
    p->writer_loop();
  });
  return w;
}

InputLogWriter::~InputLogWriter() {
  if (writer_.joinable()) {
    closing_.store(true);
    writer_.join();
  }
  if (file_) std::fclose(file_);
}

void InputLogWriter::count_dropped(uint64_t n) noexcept {
  dropped_.fetch_add(n, std::memory_order_relaxed);
  if (alarms_ != nullptr) alarms_->log_dropped_records.fetch_add(n, std::memory_order_relaxed);
}

void InputLogWriter::append(LogRecordType type, const InputHeader& h, const uint8_t* payload,
                            size_t size) noexcept {
  // The disk refused a write: nothing more reaches the file; drop and count, never wait.
  if (io_failed_.load(std::memory_order_relaxed)) {
    count_dropped(1);
    return;
  }
  const size_t need = kRecordHeaderBytes + size;
  uint64_t head = head_.load(std::memory_order_relaxed);
  for (;;) {
    const uint64_t tail = tail_.load(std::memory_order_acquire);
    if (kRingBytes - (head - tail) >= need) break;
    if (!wait_when_full_ || io_failed_.load()) {
      count_dropped(1);
      return;
    }
    std::this_thread::yield();  // simulated clock: no deadline, wait for the writer
  }
  uint8_t rec[kRecordHeaderBytes];
  rec[0] = static_cast<uint8_t>(type);
  rec[1] = static_cast<uint8_t>(h.kind);
  rec[2] = h.channel;
  rec[3] = 0;
  put_u32(rec + 4, static_cast<uint32_t>(size));
  put_u64(rec + 8, h.tick);
  put_u64(rec + 16, static_cast<uint64_t>(h.rx_time_ns));
  auto copy = [&](const uint8_t* src, size_t n) {
    for (size_t done = 0; done < n;) {
      const size_t at = static_cast<size_t>(head % kRingBytes);
      const size_t chunk = std::min(n - done, kRingBytes - at);
      std::memcpy(ring_.get() + at, src + done, chunk);
      done += chunk;
      head += chunk;
    }
  };
  copy(rec, sizeof rec);
  if (size) copy(payload, size);
  head_.store(head, std::memory_order_release);
}

void InputLogWriter::on_inputs(const InputBatch& batch) noexcept {
  for (size_t i = 0; i < batch.size(); ++i) {
    const InputView in = batch[i];
    append(LogRecordType::kInput, in.header, in.bytes.data(), in.bytes.size());
  }
}

void InputLogWriter::on_tick_end(uint64_t tick, int64_t sim_time_ns, uint64_t state_hash) noexcept {
  uint8_t p[16];
  put_u64(p, state_hash);
  put_u64(p + 8, static_cast<uint64_t>(sim_time_ns));
  InputHeader h;
  h.tick = tick;
  append(LogRecordType::kTickEnd, h, p, sizeof p);
}

// Writes `n` bytes holding `records` whole records straight to the file descriptor (no
// stdio buffer hides a failure); a failed write raises the alarm and counts them dropped.
void InputLogWriter::write_out(const uint8_t* p, size_t n, uint64_t records) noexcept {
  if (io_failed_.load(std::memory_order_relaxed)) {
    count_dropped(records);
    return;
  }
  const int fd = fileno(file_);
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, p + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      io_errno_.store(w < 0 ? errno : ENOSPC, std::memory_order_relaxed);
      io_failed_.store(true, std::memory_order_relaxed);
      if (alarms_ != nullptr) {
        alarms_->log_errno.store(io_errno_.load(std::memory_order_relaxed), std::memory_order_relaxed);
        alarms_->bits.fetch_or(kIoAlarmLogWrite, std::memory_order_relaxed);
      }
      count_dropped(records);  // a record written in part is lost too (the replay stops there)
      return;
    }
    done += static_cast<size_t>(w);
  }
}

void InputLogWriter::writer_loop() {
  uint8_t hdr[kRecordHeaderBytes];
  auto copy_out = [&](uint64_t from, size_t n, uint8_t* dst) {
    for (size_t done = 0; done < n;) {
      const size_t at = static_cast<size_t>((from + done) % kRingBytes);
      const size_t chunk = std::min(n - done, kRingBytes - at);
      std::memcpy(dst + done, ring_.get() + at, chunk);
      done += chunk;
    }
  };
  for (;;) {
    const bool closing = closing_.load(std::memory_order_acquire);
    const uint64_t head = head_.load(std::memory_order_acquire);
    uint64_t tail = tail_.load(std::memory_order_relaxed);
    uint64_t batched = 0;
    out_.clear();
    // Whole records only (the kernel publishes head_ after a complete record).
    while (tail < head) {
      copy_out(tail, kRecordHeaderBytes, hdr);
      const size_t total = kRecordHeaderBytes + get_u32(hdr + 4);
      const size_t at = out_.size();
      out_.resize(at + total);
      copy_out(tail, total, out_.data() + at);
      ++batched;
      tail += total;
      if (out_.size() >= kOutBytes) {
        write_out(out_.data(), out_.size(), batched);
        out_.clear();
        batched = 0;
      }
      tail_.store(tail, std::memory_order_release);
    }
    if (!out_.empty()) write_out(out_.data(), out_.size(), batched);
    if (closing) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

bool InputLogWriter::close(uint64_t ticks, uint64_t final_hash, std::string& error) {
  uint8_t p[24];
  put_u64(p, ticks);
  put_u64(p + 8, final_hash);
  put_u64(p + 16, dropped_records());
  InputHeader h;
  h.tick = ticks;
  const bool was_wait = wait_when_full_;
  wait_when_full_ = true;  // the run is over: the end record must not be dropped
  append(LogRecordType::kEnd, h, p, sizeof p);
  wait_when_full_ = was_wait;
  closing_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  bool ok = !io_failed_.load();
  if (std::fclose(file_) != 0) ok = false;
  file_ = nullptr;
  if (!ok) {
    error = "input log: write failed (" + std::generic_category().message(io_errno_.load()) + "); " +
            std::to_string(dropped_records()) + " records dropped, the log ends early (keel replay replays it as partial)";
  }
  if (ok && dropped_records() > 0) {
    error = "input log: " + std::to_string(dropped_records()) +
            " records dropped (ring full); the log is incomplete";
  }
  return ok;
}

std::optional<InputLog> read_input_log(const std::string& path, std::string& error) {
  std::string text;
  std::string why;
  if (!io::read_regular_file(path, kMaxInputLogBytes, "an input log", text, why)) {
    error = path + ": " + why;
    return std::nullopt;
  }
  const std::vector<uint8_t> data(text.begin(), text.end());
  text = std::string();
  auto fail = [&](size_t off, const std::string& what) {
    error = path + ": offset " + std::to_string(off) + ": " + what;
    return std::nullopt;
  };
  if (data.size() < 16 || std::memcmp(data.data(), kMagic, 8) != 0) {
    return fail(0, "not a Keel input log (bad magic)");
  }
  InputLog log;
  log.version = get_u32(data.data() + 8);
  if (log.version != kInputLogVersion) {
    return fail(8, "unsupported log version " + std::to_string(log.version) + " (this Keel reads " +
                       std::to_string(kInputLogVersion) + ")");
  }
  const uint32_t cfg_len = get_u32(data.data() + 12);
  if (16 + static_cast<size_t>(cfg_len) > data.size()) return fail(12, "configuration truncated");
  log.config_text.assign(reinterpret_cast<const char*>(data.data() + 16), cfg_len);
  size_t off = 16 + cfg_len;
  while (off < data.size()) {
    auto cut_short = [&](const std::string& what) {
      log.end_offset = off;
      log.end_note = path + ": offset " + std::to_string(off) + ": " + what +
                     " (the run was cut short: kill -9, power loss or a full disk)";
    };
    if (data.size() - off < kRecordHeaderBytes) {
      cut_short("the log ends inside a record header (" + std::to_string(data.size() - off) + " of " +
                std::to_string(kRecordHeaderBytes) + " bytes)");
      break;
    }
    const uint8_t* r = data.data() + off;
    LogRecord rec;
    if (r[0] < 1 || r[0] > 3) return fail(off, "unknown record type " + std::to_string(r[0]));
    rec.type = static_cast<LogRecordType>(r[0]);
    rec.header.kind = static_cast<InputKind>(r[1]);
    rec.header.channel = r[2];
    rec.header.size = get_u32(r + 4);
    rec.header.tick = get_u64(r + 8);
    rec.header.rx_time_ns = static_cast<int64_t>(get_u64(r + 16));
    if (rec.header.size > kMaxInputBytes) {
      return fail(off, "record size " + std::to_string(rec.header.size) + " is over the " +
                           std::to_string(kMaxInputBytes) + "-byte input limit");
    }
    if (data.size() - off - kRecordHeaderBytes < rec.header.size) {
      cut_short("the log ends inside a record (" + std::to_string(data.size() - off - kRecordHeaderBytes) +
                " of its " + std::to_string(rec.header.size) + " payload bytes)");
      break;
    }
    rec.payload.assign(r + kRecordHeaderBytes, r + kRecordHeaderBytes + rec.header.size);
    if (rec.type == LogRecordType::kInput &&
        (r[1] < 1 || r[1] > kInputKindMax)) {
      return fail(off, "unknown input kind " + std::to_string(r[1]));
    }
    if (rec.type == LogRecordType::kTickEnd) {
      if (rec.payload.size() != 16) return fail(off, "bad tick-end record");
      if (rec.header.tick != log.tick_hashes.size()) {
        return fail(off, "tick-end for tick " + std::to_string(rec.header.tick) + ", expected " +
                             std::to_string(log.tick_hashes.size()));
      }
      log.tick_hashes.push_back(get_u64(rec.payload.data()));
    }
    if (rec.type == LogRecordType::kEnd) {
      if (rec.payload.size() != 24) return fail(off, "bad end record");
      log.complete = true;
      log.ticks = get_u64(rec.payload.data());
      log.final_hash = get_u64(rec.payload.data() + 8);
      log.dropped_records = get_u64(rec.payload.data() + 16);
    }
    off += kRecordHeaderBytes + rec.header.size;
    log.records.push_back(std::move(rec));
  }
  if (!log.complete) {
    // Cut short: replay every tick whose tick-end record is there (the inputs of a last,
    // unfinished tick are not replayed: its hash was never recorded).
    log.ticks = log.tick_hashes.size();
    if (log.end_note.empty()) {
      log.end_offset = off;
      log.end_note = path + ": offset " + std::to_string(off) + ": the log ends after " +
                     std::to_string(log.ticks) + " ticks without its end record (the run was cut short)";
    }
  }
  return log;
}

ReplaySource::ReplaySource(const InputLog& log) : log_(log), last_tick_(log.ticks) {}

void ReplaySource::poll(uint64_t tick, int64_t /*sim_time_ns*/, InputBatch& batch) noexcept {
  next_tick_ = tick + 1;
  while (next_ < log_.records.size()) {
    const LogRecord& r = log_.records[next_];
    if (r.type != LogRecordType::kInput) {
      if (r.header.tick > tick || r.type == LogRecordType::kEnd) return;
      ++next_;  // tick end of this or an earlier tick
      continue;
    }
    if (r.header.tick > tick) return;
    // Logged inputs of this tick (an earlier tick's leftovers cannot exist: the writer
    // logs exactly what each tick drained).
    if (batch.push(r.header.kind, r.header.channel, r.header.rx_time_ns, r.payload) != Status::kOk) {
      return;  // cannot happen with the same batch bounds; the verifier reports divergence
    }
    ++next_;
  }
}

// Every logged tick has been fed (a log with a header and no tick: at once).
bool ReplaySource::exhausted() const noexcept { return next_tick_ >= last_tick_; }

void ReplayVerifier::on_tick_end(uint64_t tick, int64_t /*sim_time_ns*/, uint64_t state_hash) noexcept {
  if (tick >= log_.tick_hashes.size()) return;
  ++checked_;
  if (!diverged_ && log_.tick_hashes[tick] != state_hash) {
    diverged_ = true;
    first_bad_tick_ = tick;
  }
}

}  // namespace keel::kernel
