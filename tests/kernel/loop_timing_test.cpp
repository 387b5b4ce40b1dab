// The loop's deadline handling, on the simulated clock: each fake component *spends*
// simulated time, so overruns, lateness and skipped slots are exact (no sleeps, no wall clock).
#include <CppUTest/TestHarness.h>

#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "kernel/clock.hpp"
#include "kernel/kernel.hpp"

using namespace keel::kernel;

namespace {

constexpr int64_t kMs = 1'000'000;

// Spends a scripted amount of simulated time in the step phase of given ticks.
class SpendingComponent final : public Component {
 public:
  explicit SpendingComponent(SimClock& c) : clock_(c) {}
  std::string_view name() const noexcept override { return "spender"; }
  void step(const TickContext& ctx) noexcept override {
    auto it = cost_ns_.find(ctx.tick);
    if (it != cost_ns_.end()) clock_.spend(it->second);
    starts_.push_back(clock_.now_ns());
  }
  std::map<uint64_t, int64_t> cost_ns_;
  std::vector<int64_t> starts_;

 private:
  SimClock& clock_;
};

// Records the order phases are called in.
class PhaseRecorder final : public Component {
 public:
  std::string_view name() const noexcept override { return "recorder"; }
  void on_input(const InputView&, const TickContext&) noexcept override { trace += 'i'; }
  void arbitrate(const TickContext&) noexcept override { trace += 'a'; }
  void actuate(const TickContext&) noexcept override { trace += 'u'; }
  void step(const TickContext&) noexcept override { trace += 's'; }
  void emit(const TickContext&) noexcept override { trace += 'e'; }
  std::string trace;
};

class OneInputPerTick final : public InputSource {
 public:
  void poll(uint64_t tick, int64_t, InputBatch& batch) noexcept override {
    const uint8_t b[1] = {static_cast<uint8_t>(tick)};
    (void)batch.push(InputKind::kCommand, 0, 0, b);
  }
};

struct Run {
  SimClock clock{1'000 * kMs};
  SpendingComponent spender{clock};
  std::unique_ptr<Kernel> k;
  Run(double rate_hz, uint64_t ticks, uint32_t max_catchup = 3) {
    KernelConfig cfg;
    cfg.rate_hz = rate_hz;
    cfg.max_ticks = ticks;
    cfg.max_catchup_ticks = max_catchup;
    k = std::make_unique<Kernel>(cfg, clock);
    k->add_component(&spender);
  }
  void go() {
    k->freeze();
    std::atomic<bool> stop{false};
    k->run(stop);
  }
};

}  // namespace

TEST_GROUP(KernelLoop){};

TEST(KernelLoop, TicksStartOnAnAbsoluteGridWhenOnTime) {
  Run r(100.0, 20);
  r.go();
  CHECK_EQUAL(20u, r.k->ticks());
  CHECK_EQUAL(0u, r.k->stats().overruns);
  CHECK_EQUAL(0, r.k->stats().max_lateness_ns);
  for (size_t k = 0; k < r.spender.starts_.size(); ++k) {
    LONGS_EQUAL(1'000 * kMs + static_cast<int64_t>(k) * 10 * kMs, r.spender.starts_[k]);
  }
  // Simulated time is exactly ticks x dt.
  LONGS_EQUAL(200 * kMs, r.k->sim_time_ns());
}

TEST(KernelLoop, CostsBelowThePeriodNeverDrift) {
  // Each tick spends 9.9 ms of a 10 ms period: relative sleeps would drift by the cost;
  // absolute deadlines keep every start on the grid.
  Run r(100.0, 500);
  for (uint64_t k = 0; k < 500; ++k) r.spender.cost_ns_[k] = 9'900'000;
  r.go();
  CHECK_EQUAL(0u, r.k->stats().overruns);
  LONGS_EQUAL(1'000 * kMs + 499 * 10 * kMs + 9'900'000, r.spender.starts_.back());
}

TEST(KernelLoop, ShortOverrunIsCaughtUpWithExactLateness) {
  // dt = 10 ms. Tick 3 starts at 30 ms and costs 25 ms (ends at 55 ms).
  // Tick 4 (deadline 40) starts at once at 55: late 15 ms, ends 55 > 50: overrun.
  // Tick 5 (deadline 50) starts at 55: late 5 ms, ends 55 < 60: back on the grid.
  Run r(100.0, 10);
  r.spender.cost_ns_[3] = 25 * kMs;
  r.go();
  CHECK_EQUAL(2u, r.k->stats().overruns);
  CHECK_EQUAL(0u, r.k->stats().skipped_slots);
  LONGS_EQUAL(15 * kMs, r.k->stats().max_lateness_ns);
  CHECK_EQUAL(10u, r.k->ticks());
  // The lateness histogram holds the two late ticks in their 1-2-5 buckets.
  const auto& hist = r.k->stats().lateness_hist;
  CHECK_EQUAL(8u, hist[0]);   // < 10 us: the eight on-time ticks
  CHECK_EQUAL(1u, hist[9]);   // 5 ms .. 10 ms: tick 5 (5 ms late)
  CHECK_EQUAL(1u, hist[10]);  // 10 ms .. 20 ms: tick 4 (15 ms late)
  // Tick 6 is on its own deadline again: no drift.
  LONGS_EQUAL(1'000 * kMs + 60 * kMs, r.spender.starts_[6]);
}

TEST(KernelLoop, LatenessQuantilesFromTheFineHistogram) {
  // Exact below 32 us; above, the floor of a 1/16-octave bin (within 6 % of the value).
  TickStats s;
  CHECK_EQUAL(0, s.lateness_quantile_us(0.5));
  for (int i = 0; i < 98; ++i) s.record_lateness(7'400);  // 7 us (truncated like cyclictest)
  s.record_lateness(1'000'000);                            // 1 ms
  s.record_lateness(15'000'000);                           // 15 ms
  CHECK_EQUAL(7, s.lateness_quantile_us(0.50));
  CHECK_EQUAL(7, s.lateness_quantile_us(0.98));
  const int64_t p99 = s.lateness_quantile_us(0.99);
  CHECK(p99 <= 1'000 && p99 > 940);
  const int64_t top = s.lateness_quantile_us(1.0);
  CHECK(top <= 15'000 && top > 14'000);
  // Every bin's floor maps back to that bin, and floors increase.
  for (size_t b = 1; b + 1 < kLatenessFineBins; ++b) {
    CHECK_EQUAL(b, lateness_fine_bin(lateness_fine_floor_us(b)));
    CHECK(lateness_fine_floor_us(b) > lateness_fine_floor_us(b - 1));
  }
}

TEST(KernelLoop, LongStallSkipsSlotsAfterTheCatchUpLimit) {
  // Tick 3 costs 100 ms (ends at 130). With max_catchup_ticks = 3, ticks 4, 5, 6 run at
  // once (late 90, 80, 70 ms); each ends after its successor's deadline, so ticks 3..6
  // are 4 overruns. After the third catch-up tick the kernel is still behind: slots 7..13
  // are skipped (7 slots) and tick 7 runs on the next boundary, 140 ms.
  Run r(100.0, 12, 3);
  r.spender.cost_ns_[3] = 100 * kMs;
  r.go();
  CHECK_EQUAL(4u, r.k->stats().overruns);
  CHECK_EQUAL(7u, r.k->stats().skipped_slots);
  LONGS_EQUAL(90 * kMs, r.k->stats().max_lateness_ns);
  LONGS_EQUAL(1'000 * kMs + 140 * kMs, r.spender.starts_[7]);
  // Simulated time counts executed ticks only: skipped slots are reported, never hidden.
  LONGS_EQUAL(120 * kMs, r.k->sim_time_ns());
}

TEST(KernelLoop, NoCatchUpSkipsAtOnce) {
  Run r(50.0, 5, 0);
  r.spender.cost_ns_[1] = 50 * kMs;  // dt 20 ms; tick 1 starts 20, ends 70
  r.go();
  CHECK_EQUAL(1u, r.k->stats().overruns);
  CHECK_EQUAL(2u, r.k->stats().skipped_slots);  // slots 2, 3 skipped; tick 2 at 80
  LONGS_EQUAL(1'000 * kMs + 80 * kMs, r.spender.starts_[2]);
}

TEST(KernelLoop, PhasesRunInFixedOrderAndInputsReachOnInput) {
  SimClock clock;
  KernelConfig cfg;
  cfg.max_ticks = 2;
  Kernel k(cfg, clock);
  OneInputPerTick src;
  PhaseRecorder rec;
  k.add_source(&src);
  k.add_component(&rec);
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  STRCMP_EQUAL("iauseiause", rec.trace.c_str());
  CHECK_EQUAL(2u, k.inputs());
  CHECK_EQUAL(1u, k.stats().max_inputs_per_tick);
}

TEST(KernelLoop, PerPhaseExecutionTimeIsMeasured) {
  Run r(100.0, 4);
  r.spender.cost_ns_[2] = 3 * kMs;
  r.go();
  LONGS_EQUAL(3 * kMs, r.k->stats().phase[static_cast<size_t>(Phase::kStep)].max_ns);
  LONGS_EQUAL(3 * kMs, r.k->stats().phase[static_cast<size_t>(Phase::kStep)].total_ns);
  LONGS_EQUAL(0, r.k->stats().phase[static_cast<size_t>(Phase::kDrain)].max_ns);
}

TEST(KernelLoop, FreezeRequestStopsSimulatedTimeAndResumeRestartsIt) {
  SimClock clock;
  KernelConfig cfg;
  cfg.max_ticks = 6;
  Kernel k(cfg, clock);
  struct Freezer final : Component {
    std::string_view name() const noexcept override { return "freezer"; }
    void emit(const TickContext& ctx) noexcept override {
      if (ctx.tick == 1) ctx.control->request_freeze(true);
      if (ctx.tick == 3) ctx.control->request_freeze(false);
      if (ctx.frozen) ++frozen_ticks;
    }
    int frozen_ticks = 0;
  } f;
  k.add_component(&f);
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  CHECK_EQUAL(2, f.frozen_ticks);  // ticks 2 and 3 were frozen
  LONGS_EQUAL(4 * 20 * kMs, k.sim_time_ns());
}

TEST(KernelLoop, RejectsRatesOutsideTenToAThousandHertz) {
  KernelConfig cfg;
  cfg.rate_hz = 5;
  CHECK_TRUE(validate(cfg).has_value());
  cfg.rate_hz = 1001;
  CHECK_TRUE(validate(cfg).has_value());
  cfg.rate_hz = 1000;
  CHECK_FALSE(validate(cfg).has_value());
  cfg.rate_hz = 10;
  CHECK_FALSE(validate(cfg).has_value());
  cfg.rate_hz = 30;  // 33,333,333.3 ns per tick: not a whole number
  CHECK_TRUE(validate(cfg).has_value());
}

namespace {

// Burns real CPU in the step phase of the given ticks; the simulated clock does not move.
class CpuBurner final : public Component {
 public:
  CpuBurner(uint64_t a, uint64_t b, int64_t ns) : a_(a), b_(b), ns_(ns) {}
  std::string_view name() const noexcept override { return "burner"; }
  void step(const TickContext& ctx) noexcept override {
    if (ctx.tick != a_ && ctx.tick != b_) return;
    const int64_t start = thread_cpu_time_ns();
    while (thread_cpu_time_ns() - start < ns_) {
    }
  }

 private:
  uint64_t a_, b_;
  int64_t ns_;
};

constexpr uint64_t kEvery = TickStats::kCpuSampleEvery;

}  // namespace

// max_tick_cpu_ns is the work of the worst sampled tick on the thread's CPU clock, measured
// even when the kernel's clock is simulated (and so reports no execution time at all); the
// CPU clock is read on one tick in kCpuSampleEvery only (ticks 0, 64, ...), per phase too.
TEST(KernelLoop, WorstTickCpuTimeIsTheSampledThreadsWorkNotTheKernelClock) {
  Run r(50.0, kEvery + 5);
  CpuBurner burner(2, kEvery, 3 * kMs);  // tick 2 is not sampled, tick kEvery is
  r.k->add_component(&burner);
  r.go();
  const TickStats& s = r.k->stats();
  CHECK_EQUAL(0, s.max_tick_ns);
  LONGS_EQUAL(2, s.cpu_samples);  // ticks 0 and kEvery
  CHECK(s.max_tick_cpu_ns >= 3 * kMs);
  CHECK(s.max_tick_cpu_ns < 1'000 * kMs);
  const PhaseTime& step = s.phase_cpu[static_cast<size_t>(Phase::kStep)];
  CHECK(step.max_ns >= 3 * kMs);
  CHECK(step.total_ns < 2 * step.max_ns);  // only tick kEvery's burn was sampled, not tick 2's
  CHECK(s.cpu_sampled_total_ns >= step.total_ns);
  CHECK(r.k->run_cpu_ns() >= 6 * kMs);  // run() counts every tick's CPU: both burns
}

// On a real clock the sampled CPU window lies inside the tick's wall window: the CPU figure
// never exceeds the wall figure because of its own measuring.
TEST(KernelLoop, SampledTickCpuNeverExceedsTheTicksWallTime) {
  MonotonicClock clock;
  KernelConfig cfg;
  cfg.rate_hz = 1000;
  cfg.max_ticks = 3 * kEvery;
  Kernel k(cfg, clock);
  CpuBurner burner(kEvery, 2 * kEvery, kMs / 5);
  k.add_component(&burner);
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  const TickStats& s = k.stats();
  LONGS_EQUAL(3, s.cpu_samples);
  CHECK(s.max_tick_cpu_ns >= kMs / 5);
  CHECK(s.max_tick_cpu_ns <= s.max_tick_ns);
}

namespace {
// Records each tick's TickContext::deadline_ns and the clock at its emit.
class DeadlineRecorder final : public Component {
 public:
  explicit DeadlineRecorder(Clock& c) : clock_(c) {}
  std::string_view name() const noexcept override { return "deadlines"; }
  void emit(const TickContext& ctx) noexcept override {
    if (n < deadlines.size()) {
      deadlines[n] = ctx.deadline_ns;
      at[n] = clock_.now_ns();
      ++n;
    }
  }
  std::array<int64_t, 64> deadlines{}, at{};
  size_t n = 0;

 private:
  Clock& clock_;
};
}  // namespace

// Components get the slot's wall deadline (t0 + slot·dt) on a real clock, so an I/O thread
// can sleep to the next one (the DDS publisher); never with a simulated clock, nor in
// run_one_tick, where there is no wall schedule.
TEST(KernelLoop, TickContextCarriesTheSlotsWallDeadlineOnARealClockOnly) {
  MonotonicClock wall;
  KernelConfig cfg;
  cfg.rate_hz = 1000;
  cfg.max_ticks = 20;
  Kernel k(cfg, wall);
  DeadlineRecorder rec(wall);
  k.add_component(&rec);
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  LONGS_EQUAL(20, rec.n);
  for (size_t i = 0; i < rec.n; ++i) {
    CHECK(rec.deadlines[i] > 0);
    CHECK(rec.deadlines[i] <= rec.at[i]);  // a tick runs at or after its deadline
    if (i > 0) {  // on the grid: whole periods apart (slots skipped under load stay on it)
      const int64_t gap = rec.deadlines[i] - rec.deadlines[i - 1];
      CHECK(gap >= kMs && gap % kMs == 0);
    }
  }
  k.run_one_tick();
  LONGS_EQUAL(0, rec.deadlines[20]);

  SimClock sim(1'000 * kMs);
  Kernel ks(cfg, sim);
  DeadlineRecorder srec(sim);
  ks.add_component(&srec);
  ks.freeze();
  ks.run(stop);
  LONGS_EQUAL(20, srec.n);
  for (size_t i = 0; i < srec.n; ++i) LONGS_EQUAL(0, srec.deadlines[i]);
}
