// Issue 15 item 19: a run's duration limit counts simulated time, so ticks frozen by DIS
// Stop/Freeze (which do not advance simulated time) do not shorten the run.
#include <CppUTest/TestHarness.h>

#include <atomic>

#include "kernel/clock.hpp"
#include "kernel/kernel.hpp"

using namespace keel::kernel;

namespace {

// Freezes the kernel on tick `from` and resumes it on tick `to` (as DIS siman would).
class Freezer final : public Component {
 public:
  Freezer(uint64_t from, uint64_t to) : from_(from), to_(to) {}
  std::string_view name() const noexcept override { return "freezer"; }
  void arbitrate(const TickContext& ctx) noexcept override {
    if (ctx.tick == from_) ctx.control->request_freeze(true);
    if (ctx.tick == to_) ctx.control->request_freeze(false);
    if (ctx.frozen) ++frozen_ticks;
  }
  uint64_t frozen_ticks = 0;

 private:
  uint64_t from_, to_;
};

}  // namespace

TEST_GROUP(KernelDuration){};

TEST(KernelDuration, MaxSimTimeCountsSimulatedSecondsNotFrozenTicks) {
  SimClock clock;
  KernelConfig cfg;
  cfg.rate_hz = 50;
  cfg.max_sim_time_ns = 2'000'000'000;  // --duration 2
  Kernel k(cfg, clock);
  Freezer f(10, 60);  // frozen from tick 11 to tick 60 inclusive: 50 ticks
  k.add_component(&f);
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  LONGS_EQUAL(50, f.frozen_ticks);
  LONGS_EQUAL(2'000'000'000, k.sim_time_ns());  // the whole simulated duration
  LONGS_EQUAL(100 + 50, k.ticks());              // 100 simulated ticks + 50 frozen ones
}

TEST(KernelDuration, MaxTicksStillCountsEveryTick) {
  SimClock clock;
  KernelConfig cfg;
  cfg.rate_hz = 50;
  cfg.max_ticks = 100;
  Kernel k(cfg, clock);
  Freezer f(10, 60);
  k.add_component(&f);
  k.freeze();
  std::atomic<bool> stop{false};
  k.run(stop);
  LONGS_EQUAL(100, k.ticks());
  LONGS_EQUAL(50 * 20'000'000, k.sim_time_ns());
}
