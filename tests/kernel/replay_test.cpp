// Record and replay: a run on the simulated clock with seeded random inputs is logged,
// the log is re-run through ReplaySource, and the chained state hash matches tick by tick.
#include <CppUTest/TestHarness.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "kernel/clock.hpp"
#include "kernel/input_log.hpp"
#include "kernel/kernel.hpp"

using namespace keel::kernel;

namespace {

// Seeded random inputs of every kind and of varied sizes, a few per tick.
class ChaosSource final : public InputSource {
 public:
  explicit ChaosSource(uint32_t seed) : rng_(seed) {}
  void poll(uint64_t, int64_t sim_time_ns, InputBatch& batch) noexcept override {
    const int n = static_cast<int>(rng_() % 4);
    for (int i = 0; i < n; ++i) {
      uint8_t buf[300];
      const size_t len = rng_() % sizeof buf;
      for (size_t j = 0; j < len; ++j) buf[j] = static_cast<uint8_t>(rng_());
      const auto kind = static_cast<InputKind>(1 + rng_() % kInputKindMax);
      (void)batch.push(kind, static_cast<uint8_t>(rng_() % 3), sim_time_ns + 17, {buf, len});
    }
  }

 private:
  std::mt19937 rng_;
};

// A component whose state depends nonlinearly on every input byte.
class Integrator final : public Component {
 public:
  std::string_view name() const noexcept override { return "integrator"; }
  void on_input(const InputView& in, const TickContext&) noexcept override {
    for (uint8_t b : in.bytes) x_ = std::sin(x_ + b * 0.001 + static_cast<double>(in.header.kind));
    ++count_;
  }
  void step(const TickContext& ctx) noexcept override { x_ += ctx.dt_s * std::cos(x_); }
  void hash_state(StateHasher& h) const noexcept override {
    h.f64(x_);
    h.u64(count_);
  }

 private:
  double x_ = 0.25;
  uint64_t count_ = 0;
};

std::string temp_path(const char* tag) {
  return "/tmp/keel-test-" + std::string(tag) + "-" + std::to_string(getpid()) + ".log";
}

struct Result {
  uint64_t hash;
  uint64_t ticks;
  uint64_t inputs;
};

Result record(const std::string& path, uint64_t ticks, uint32_t seed) {
  SimClock clock;
  KernelConfig cfg;
  cfg.rate_hz = 100;
  cfg.max_ticks = ticks;
  Kernel k(cfg, clock);
  ChaosSource src(seed);
  Integrator integ;
  std::string err;
  auto log = InputLogWriter::open(path, "[kernel]\nrate_hz = 100\n", true, err);
  CHECK_TEXT(log != nullptr, err.c_str());
  k.add_source(&src);
  k.add_component(&integ);
  k.add_recorder(log.get());
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  CHECK_TEXT(log->close(k.ticks(), k.state_hash(), err), err.c_str());
  return {k.state_hash(), k.ticks(), k.inputs()};
}

struct ReplayResult {
  uint64_t hash;
  bool diverged;
  uint64_t first_bad;
  uint64_t checked;
};

ReplayResult replay(const InputLog& log) {
  SimClock clock;
  KernelConfig cfg;
  cfg.rate_hz = 100;
  cfg.max_ticks = log.ticks;
  Kernel k(cfg, clock);
  ReplaySource src(log);
  ReplayVerifier verifier(log);
  Integrator integ;
  k.add_source(&src);
  k.add_component(&integ);
  k.add_recorder(&verifier);
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  return {k.state_hash(), verifier.diverged(), verifier.first_divergent_tick(),
          verifier.checked_ticks()};
}

}  // namespace

TEST_GROUP(InputLog) {
  std::string path;
  void setup() override { path = temp_path("replay"); }
  void teardown() override { std::remove(path.c_str()); }
};

TEST(InputLog, ReplayReproducesTheStateHashEveryTick) {
  const Result live = record(path, 2000, 42);
  CHECK(live.inputs > 1000);  // the log really carries inputs
  std::string err;
  auto log = read_input_log(path, err);
  CHECK_TEXT(log.has_value(), err.c_str());
  CHECK_TRUE(log->complete);
  CHECK_EQUAL(2000u, log->ticks);
  CHECK_EQUAL(live.hash, log->final_hash);
  STRCMP_EQUAL("[kernel]\nrate_hz = 100\n", log->config_text.c_str());
  const ReplayResult r = replay(*log);
  CHECK_FALSE(r.diverged);
  CHECK_EQUAL(2000u, r.checked);
  CHECK_EQUAL(live.hash, r.hash);
}

TEST(InputLog, DifferentInputsGiveDifferentHashes) {
  const Result a = record(path, 200, 1);
  const Result b = record(path, 200, 2);
  CHECK(a.hash != b.hash);
  const Result c = record(path, 200, 1);
  CHECK_EQUAL(a.hash, c.hash);  // and the same inputs the same hash
}

TEST(InputLog, AChangedInputByteIsCaughtAtItsTick) {
  (void)record(path, 300, 7);
  std::string err;
  auto log = read_input_log(path, err);
  CHECK_TEXT(log.has_value(), err.c_str());
  // Flip one byte of the first non-empty input at or after tick 150.
  uint64_t tampered_tick = 0;
  for (auto& rec : log->records) {
    if (rec.type == LogRecordType::kInput && rec.header.tick >= 150 && !rec.payload.empty()) {
      rec.payload[0] ^= 0x01;
      tampered_tick = rec.header.tick;
      break;
    }
  }
  CHECK(tampered_tick >= 150);
  const ReplayResult r = replay(*log);
  CHECK_TRUE(r.diverged);
  CHECK_EQUAL(tampered_tick, r.first_bad);
}

TEST(InputLog, MalformedLogsAreRefusedWithTheOffset) {
  (void)record(path, 20, 3);
  std::string err;
  // Truncated mid-record (the end record): not malformed but cut short (issue 15 item 4):
  // every complete tick is kept, and the log says where and why it ends.
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    std::vector<uint8_t> data(1 << 20);
    data.resize(std::fread(data.data(), 1, data.size(), f));
    std::fclose(f);
    f = std::fopen(path.c_str(), "wb");
    std::fwrite(data.data(), 1, data.size() - 5, f);
    std::fclose(f);
  }
  {
    auto cut = read_input_log(path, err);
    CHECK_TRUE(cut.has_value());
    CHECK_FALSE(cut->complete);
    UNSIGNED_LONGS_EQUAL(20, cut->ticks);
    CHECK_TEXT(cut->end_note.find("offset") != std::string::npos, cut->end_note.c_str());
    CHECK_TEXT(cut->end_note.find("ends inside a record") != std::string::npos, cut->end_note.c_str());
  }
  // A complete record header with an impossible size is damage, not a cut: refused.
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    std::vector<uint8_t> data(1 << 20);
    data.resize(std::fread(data.data(), 1, data.size(), f));
    std::fclose(f);
    const uint32_t cfg = static_cast<uint32_t>(data[12] | data[13] << 8 | data[14] << 16 | data[15] << 24);
    data[16 + cfg + 7] = 0x7f;  // first record's size: ~2 GiB
    f = std::fopen(path.c_str(), "wb");
    std::fwrite(data.data(), 1, data.size(), f);
    std::fclose(f);
  }
  CHECK_FALSE(read_input_log(path, err).has_value());
  CHECK_TEXT(err.find("offset") != std::string::npos, err.c_str());
  // Not a log at all.
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("hello, world, this is not a log", f);
    std::fclose(f);
  }
  CHECK_FALSE(read_input_log(path, err).has_value());
  CHECK_TEXT(err.find("bad magic") != std::string::npos, err.c_str());
  // A future version.
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    const uint8_t hdr[16] = {'K', 'E', 'E', 'L', 'L', 'O', 'G', 0, 9, 0, 0, 0, 0, 0, 0, 0};
    std::fwrite(hdr, 1, sizeof hdr, f);
    std::fclose(f);
  }
  CHECK_FALSE(read_input_log(path, err).has_value());
  CHECK_TEXT(err.find("unsupported log version 9") != std::string::npos, err.c_str());
}

TEST(InputLog, ACutShortLogReplaysWhatItHolds) {
  (void)record(path, 50, 5);
  std::string err;
  auto log = read_input_log(path, err);
  CHECK(log.has_value());
  // Drop the end record, as after a crash.
  log->records.pop_back();
  log->complete = false;
  log->ticks = log->tick_hashes.size();
  const ReplayResult r = replay(*log);
  CHECK_FALSE(r.diverged);
  CHECK_EQUAL(50u, r.checked);
}
