// Weapons cost on the kernel thread (issue 10): one weapons step (kernel/weapons) with 32
// weapons in flight (24 heavyweight torpedoes, 4 Harpoons, 4 Tomahawks) against 16 contacts,
// at 50 Hz (the tick budget is 20 ms). Counters: allocations per tick (must be 0), weapons in flight.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "kernel/alloc_counter.hpp"
#include "kernel/weapons/weapons.hpp"

namespace {

using namespace keel::kernel;
using namespace keel::kernel::weapons;

class Contacts final : public ContactList {
 public:
  [[nodiscard]] size_t contact_count() const noexcept override { return c.size(); }
  bool contact(size_t i, Contact& out) const noexcept override {
    if (i >= c.size()) return false;
    out = c[i];
    return true;
  }
  std::array<Contact, 16> c{};
};

WeaponsConfig bench_config() {
  WeaponsConfig cfg;
  cfg.enabled = true;
  cfg.load.tubes = 4;
  TorpedoSpec& t = cfg.torpedo;
  t.speeds[0] = {28.3, 38000};
  t.speed_count = 1;
  t.max_depth_m = 800;
  t.min_depth_m = 3;
  t.turn_rate_rps = 0.35;
  t.depth_rate_mps = 5;
  t.enable_m = 1500;
  t.seeker_half_angle_rad = 0.785;
  t.acquisition_m = 2000;
  t.search_half_angle_rad = 0.52;
  t.search_period_s = 40;
  t.lethal_radius_m = 10;
  t.es_interval_s = 1;
  for (MissileSpec* m : {&cfg.harpoon, &cfg.tomahawk}) {
    m->capsule_rise_mps = 5;
    m->broach_s = 1;
    m->booster_s = 3;
    m->booster_climb_mps = 30;
    m->booster_speed_mps = 200;
    m->transition_s = 5;
    m->cruise_speed_mps = 240;
    m->cruise_alt_m = 20;
    m->terminal_m = 4000;
    m->turn_rate_rps = 0.1;
    m->climb_rate_mps = 25;
    m->range_m = 1e6;
    m->seeker_enable_m = 20000;
    m->seeker_half_angle_rad = 0.785;
    m->seeker_range_m = 30000;
    m->lethal_radius_m = 10;
    m->es_interval_s = 0.5;
  }
  Mission& mi = cfg.missions[0];
  mi.number = 1;
  mi.waypoint_count = 8;
  for (size_t i = 0; i < 8; ++i) mi.waypoints[i] = {20000.0 * static_cast<double>(i + 1), 5000.0 * static_cast<double>(i % 2), 60, 0, 0};
  mi.target = {200000, 0, 10, 0, 0};
  cfg.mission_count = 1;
  return cfg;
}

void BM_Weapons32InFlightTick(benchmark::State& state) {
  const WeaponsConfig cfg = bench_config();
  ControlState ctl;
  OwnShip own;
  own.pos_ned_m = {0, 0, 20};
  Contacts contacts;
  for (size_t i = 0; i < contacts.c.size(); ++i) {
    Contact& k = contacts.c[i];
    k.entity = static_cast<uint16_t>(i + 1);
    k.kind = 1;
    k.domain = i % 2 == 0 ? 3 : 4;
    // Far enough that nothing is hit: every weapon stays in flight for the whole run.
    k.pos_ned_m = {-30000.0 - 1000.0 * static_cast<double>(i), 500.0 * static_cast<double>(i), 0};
  }
  Rejections rej;
  WeaponsComponent w(cfg, ctl, own, &contacts, nullptr, nullptr, nullptr, nullptr, rej);
  TickContext ctx;
  ctx.dt_ns = 20'000'000;
  ctx.dt_s = 0.02;
  auto launch_all = [&] {
    for (int i = 0; w.in_flight() < 32 && i < 64; ++i) {
      const WeaponKind k = i % 8 == 0 ? WeaponKind::kHarpoon : (i % 8 == 1 ? WeaponKind::kTomahawk : WeaponKind::kTorpedo);
      (void)w.launch_free(k, 0.1 * i, 50, 28, 1, ctx);
    }
  };
  launch_all();
  const keel::alloc::Counts before = keel::alloc::this_thread();
  uint64_t ticks = 0;
  for (auto _ : state) {
    w.step(ctx);
    ctx.sim_time_ns += ctx.dt_ns;
    ++ctx.tick;
    ++ticks;
    if (w.in_flight() < 32) {
      state.PauseTiming();
      launch_all();
      state.ResumeTiming();
    }
  }
  const auto allocs = keel::alloc::delta(before).allocs;
  state.counters["in_flight"] = static_cast<double>(w.in_flight());
  state.counters["allocs_per_tick"] = ticks ? static_cast<double>(allocs) / static_cast<double>(ticks) : 0.0;
}
BENCHMARK(BM_Weapons32InFlightTick);

}  // namespace
