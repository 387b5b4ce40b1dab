// Sonar waterfall cost on the kernel thread (issue 11, Deliver 4): one waterfall row
// (kernel/sensors/sonar.hpp: kWaterfallBins bins x the audible contacts, one pass over the
// contact list) plus its hand-off into the DDS bridge's LatestRing, with 1, 8 and 32 contacts
// in range (the shipped sonar file, sea state 3). A row is due once per waterfall_interval_s
// (1 s shipped): at 50 Hz the per-tick share is this / 50. Beside it, the ring push alone.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "app/sensors_setup.hpp"
#include "config/sensors_loader.hpp"
#include "kernel/alloc_counter.hpp"
#include "kernel/sensors/sensors.hpp"

namespace {

using namespace keel::kernel;
using namespace keel::kernel::sensors;

class Contacts final : public ContactList {
 public:
  [[nodiscard]] size_t contact_count() const noexcept override { return n; }
  bool contact(size_t i, Contact& out) const noexcept override {
    if (i >= n) return false;
    out = c[i];
    return true;
  }
  std::array<Contact, 32> c{};
  size_t n = 0;
};

// Merchants at 15 kn, 2..20 km off, spread round the compass.
Contacts contacts_in_range(size_t n) {
  Contacts cl;
  cl.n = n;
  for (size_t i = 0; i < n; ++i) {
    Contact& c = cl.c[i];
    c.site = 1;
    c.application = 1;
    c.entity = static_cast<uint16_t>(i + 1);
    c.kind = 1;
    c.domain = 3;
    c.category = 17;
    const double b = 2.0 * 3.14159265358979323846 * static_cast<double>(i) / static_cast<double>(n);
    const double r = 2000.0 + 18000.0 * static_cast<double>(i % 8) / 7.0;
    c.pos_ned_m = {r * std::cos(b), r * std::sin(b), 0.0};
    c.vel_ned_mps = {0.0, 7.7, 0.0};
  }
  return cl;
}

bool shipped(SensorsConfig& cfg, std::string& err) {
  keel::config::Diagnostics diag;
  const bool ok = keel::config::load_sensors_file(keel::app::kEmbeddedSensorsFile, "sonar.toml", diag, cfg);
  err = diag.text();
  return ok && diag.ok();
}

void BM_SonarWaterfallRowAndHandOff(benchmark::State& state) {
  SensorsConfig cfg;
  std::string err;
  if (!shipped(cfg, err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  Sonar sonar(cfg, 3);
  Rng rng(5);
  const Contacts cl = contacts_in_range(static_cast<size_t>(state.range(0)));
  OwnShip own;
  own.speed_mps = 2.57;
  auto ring = std::make_unique<WaterfallRing>();
  WaterfallRow row;
  int64_t t_ns = 0;
  const auto iv_ns = static_cast<int64_t>(std::llround(cfg.sonar.waterfall_interval_s * 1e9));
  const keel::alloc::Counts a0 = keel::alloc::this_thread();
  for (auto _ : state) {
    if (!sonar.waterfall(cl, own, t_ns, rng, row)) state.SkipWithError("row not due");
    ring->push(row);
    t_ns += iv_ns;  // (a full LatestRing overwrites its oldest: nobody needs to pop here)
  }
  const auto allocs = keel::alloc::delta(a0).allocs;
  state.counters["allocs_per_row"] = static_cast<double>(allocs) / static_cast<double>(state.iterations());
  state.counters["contacts"] = static_cast<double>(cl.n);
}
BENCHMARK(BM_SonarWaterfallRowAndHandOff)->Arg(1)->Arg(8)->Arg(32);

void BM_WaterfallRingPush(benchmark::State& state) {
  auto ring = std::make_unique<WaterfallRing>();
  WaterfallRow row;
  for (auto _ : state) {
    ++row.seq;
    ring->push(row);
    benchmark::ClobberMemory();
  }
  state.counters["row_bytes"] = static_cast<double>(sizeof(WaterfallRow));
}
BENCHMARK(BM_WaterfallRingPush);

}  // namespace
