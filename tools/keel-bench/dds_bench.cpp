// The kernel thread's cost of handing samples to DDS, per tick (Bridge::emit with a live
// bridge and its I/O threads running): VehicleState fill + LatestRing push + the eventfd
// wake, with the 1 Hz health sample folded in at its real period (every 50th tick).
// Beside it, its parts: the fill alone, and the eventfd write alone.
// BM_DdsEmitPaced: the same at a tick's pace, at real deadlines with dds-pub released as in
// keel run, with 1,000 DIS remote entities (/1; /0: none) (64 handed off a tick, DRM(R,V,W)), on the kernel
// thread's CPU clock; its floor, BM_DdsFloorRingCopyPerTick, is copying the same samples into
// rings and nothing else (issue 16 item 4: the kernel thread's share of DDS down to that).
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <ctime>
#include <memory>
#include <numbers>
#include <thread>

#include "kernel/spsc_ring.hpp"
#include "net/dis/entity_table.hpp"

#include "kernel/clock.hpp"
#include "kernel/kernel.hpp"
#include "net/dds/bridge.hpp"
#include "net/dds/samples.hpp"

namespace {

using namespace keel;

uint32_t bench_domain() { return 100u + static_cast<uint32_t>(getpid() + 71) % 100u; }

void BM_DdsEmitPerTick(benchmark::State& state) {
  kernel::SimClock clock;
  kernel::KernelConfig kc;
  kernel::Kernel k(kc, clock);
  kernel::OwnShip own;
  own.pos_ned_m = {1, 2, 100};
  net::dds::DdsConfig cfg;
  cfg.domain_id = bench_domain();
  net::dds::Feeds feeds;
  feeds.ownship = &own;
  feeds.kernel = &k;
  std::string err;
  auto bridge = net::dds::Bridge::create(cfg, feeds, kc.rate_hz, err);
  if (!bridge) {
    state.SkipWithError(err.c_str());
    return;
  }
  bridge->freeze();
  kernel::TickContext ctx;
  for (auto _ : state) {
    bridge->emit(ctx);
    ++ctx.tick;
    ctx.sim_time_ns += 20'000'000;
  }
  bridge->stop();
  const auto s = bridge->stats();
  state.counters["ring_dropped"] = static_cast<double>(s.ring_dropped[0]);
  state.counters["written"] = static_cast<double>(s.written[0]);
}
BENCHMARK(BM_DdsEmitPerTick);

void BM_DdsFillVehicleState(benchmark::State& state) {
  kernel::OwnShip own;
  net::dds::VehicleStateMsg m{};
  uint64_t tick = 0;
  for (auto _ : state) {
    net::dds::fill_vehicle_state(own, tick++, m);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_DdsFillVehicleState);

void BM_DdsEventfdWake(benchmark::State& state) {
  const int fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  const uint64_t one = 1;
  uint64_t v = 0;
  for (auto _ : state) {
    [[maybe_unused]] const ssize_t n = ::write(fd, &one, sizeof one);
  }
  [[maybe_unused]] const ssize_t n = ::read(fd, &v, sizeof v);
  ::close(fd);
}
BENCHMARK(BM_DdsEventfdWake);

int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

net::dis::EntityState remote_sample(uint16_t entity) {
  net::dis::EntityState p;
  p.id = {1, 2, entity};
  p.type = {1, 4, 225, 3, 5, 1, 0};
  p.location_m = {1321681.23 + entity, -4932581.52, 3808464.30};
  p.velocity_mps = {1.5f, -2.25f, 0.1f};
  p.orientation = {0.5f, -0.1f, 0.05f};
  p.dr.algorithm = 4;  // DRM(R,V,W): the orientation rotates
  p.dr.accel_mps2 = {0.01f, 0.02f, 0.0f};
  p.dr.ang_vel_rps = {0.001f, 0.002f, 0.05f};
  p.marking.set("BENCH");
  return p;
}

struct RemoteTable {
  RemoteTable() : table(10'000, 3'600'000'000'000, origin) {
    for (uint16_t i = 1; i <= 1'000; ++i) (void)table.update(remote_sample(i), 0);
    table.step(20'000'000);
  }
  keel::dynamics::NedOrigin origin{36.9 * std::numbers::pi / 180, -75.0 * std::numbers::pi / 180};
  net::dis::EntityTable table;
};

// The kernel thread's side of keel run, paced at real deadlines: the benchmark thread sleeps
// to t0 + i·dt with clock_nanosleep(TIMER_ABSTIME) like Kernel::run, in SCHED_FIFO 50 when
// permitted (keel run's [realtime] default), and hands emit the slot's wall deadline, so
// dds-pub is released as in keel run (publisher_cpu = kernel: on this thread's CPU, by the
// same timer; any: a futex wake from emit). dt 2 ms: dds-pub drains between ticks.
void paced_emit(benchmark::State& state, net::dds::PublisherCpu where) {
  kernel::SimClock clock;
  kernel::KernelConfig kc;
  kernel::Kernel k(kc, clock);
  kernel::OwnShip own;
  own.pos_ned_m = {1, 2, 100};
  RemoteTable rt;
  net::dds::DdsConfig cfg;
  cfg.domain_id = bench_domain();
  cfg.publisher_cpu = where;
  net::dds::Feeds feeds;
  feeds.ownship = &own;
  feeds.kernel = &k;
  if (state.range(0) != 0) feeds.remotes = &rt.table;
  std::string err;
  auto bridge = net::dds::Bridge::create(cfg, feeds, kc.rate_hz, err);
  if (!bridge) {
    state.SkipWithError(err.c_str());
    return;
  }
  bridge->freeze();
  int policy = 0;
  sched_param old_sp{};
  (void)pthread_getschedparam(pthread_self(), &policy, &old_sp);
  sched_param sp{};
  sp.sched_priority = 50;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  kernel::MonotonicClock wall;
  constexpr int64_t kDt_ns = 2'000'000;
  kernel::TickContext ctx;
  ctx.dt_ns = kDt_ns;
  int64_t deadline = wall.now_ns() + kDt_ns;
  for (auto _ : state) {
    state.PauseTiming();
    while (!wall.sleep_until_ns(deadline)) {
    }
    state.ResumeTiming();
    ctx.deadline_ns = deadline;
    const int64_t c0 = thread_cpu_ns();
    bridge->emit(ctx);
    const int64_t c1 = thread_cpu_ns();
    state.SetIterationTime(static_cast<double>(c1 - c0) * 1e-9);
    ++ctx.tick;
    ctx.sim_time_ns += 20'000'000;
    deadline += kDt_ns;
    if (deadline < wall.now_ns()) deadline = wall.now_ns() + kDt_ns;  // Pause/Resume overran a slot
  }
  (void)pthread_setschedparam(pthread_self(), policy, &old_sp);
  bridge->stop();
  const auto s = bridge->stats();
  const auto n = static_cast<double>(state.iterations());
  state.counters["remote_handed_off_per_tick"] =
      static_cast<double>(s.handed_off[static_cast<size_t>(net::dds::Topic::kRemoteEntities)]) / n;
  state.counters["ring_dropped"] = static_cast<double>(s.ring_dropped[0] + s.ring_dropped[2]);
  state.counters["written_per_tick"] = static_cast<double>(s.written[0]) / n;
  state.counters["wakes_per_tick"] = static_cast<double>(s.pub_wakes) / n;
  state.counters["released_per_tick"] = static_cast<double>(s.pub_released) / n;
  state.counters["fifo"] = fifo ? 1 : 0;
}

void BM_DdsEmitPaced(benchmark::State& state) { paced_emit(state, net::dds::PublisherCpu::kKernel); }
BENCHMARK(BM_DdsEmitPaced)->Arg(1)->Arg(0)->UseManualTime()->Iterations(400);  // 1: with the remotes

// The same with [dds] publisher_cpu = "any": dds-pub anywhere, a futex wake from every emit.
void BM_DdsEmitPacedAnyCpu(benchmark::State& state) { paced_emit(state, net::dds::PublisherCpu::kAny); }
BENCHMARK(BM_DdsEmitPacedAnyCpu)->Arg(1)->UseManualTime()->Iterations(400);

// The floor: a VehicleState and 64 remote entity records copied into rings of the bridge's
// sizes, on the same CPU clock: the same samples emit hands off (copy_remote: every stored
// field dds-pub needs, the dead-reckoning terms included, as plain copies), without the
// bridge's bookkeeping, round robin and release of dds-pub.
void BM_DdsFloorRingCopyPerTick(benchmark::State& state) {
  RemoteTable rt;
  kernel::OwnShip own;
  auto vring = std::make_unique<kernel::LatestRing<net::dds::VehicleStateMsg, 8>>();
  auto rring = std::make_unique<kernel::LatestRing<net::dds::RemoteRecord, 1024>>();
  net::dds::VehicleStateMsg vs{};
  net::dds::RemoteRecord rr{};
  size_t next = 0;
  for (auto _ : state) {
    state.PauseTiming();
    while (vring->pop(vs)) {
    }
    while (rring->pop(rr)) {
    }
    state.ResumeTiming();
    const int64_t c0 = thread_cpu_ns();
    net::dds::fill_vehicle_state(own, 1, vs);
    vring->push(vs);
    for (int i = 0; i < 64; ++i, next = (next + 1) % rt.table.size()) {
      net::dds::copy_remote(rt.table, next, 20'000'000, rr);
      rring->push(rr);
    }
    const int64_t c1 = thread_cpu_ns();
    state.SetIterationTime(static_cast<double>(c1 - c0) * 1e-9);
  }
}
BENCHMARK(BM_DdsFloorRingCopyPerTick)->UseManualTime()->Iterations(400);

}  // namespace
