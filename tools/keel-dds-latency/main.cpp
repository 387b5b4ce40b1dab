// keel-dds-latency: the two halves of the VehicleState latency benchmark.
//   keel-dds-latency pub --rate 200 --duration 10 [--domain D]
//     runs a Keel kernel on the real clock with the DDS bridge and a component that
//     stamps OwnShip.t_sample_ns with CLOCK_MONOTONIC each tick: the real hand-off path
//     (emit -> LatestRing -> futex wake -> dds-pub -> dds_write).
//   keel-dds-latency pub --raw --rate 200 --duration 10 [--domain D]
//     the Cyclone-only floor of that stream: one thread, Keel's writer and QoS, dds_write
//     at the rate with t_sample_ns stamped just before it (no kernel, no hand-off).
//   keel-dds-latency sub --count 1000 [--timeout S] [--domain D]
//     receives and prints one JSON object: count, p50/p90/p99/max one-way latency in us,
//     and p50/p90 of its part from dds_write to dds_take (the source timestamp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctime>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/cli.hpp"
#include <nlohmann/json.hpp>

#include "kernel/clock.hpp"
#include "kernel/kernel.hpp"
#include "net/dds/bridge.hpp"
#include "net/dds/latency.hpp"

namespace {

class Stamp final : public keel::kernel::Component {
 public:
  explicit Stamp(keel::kernel::OwnShip& s) : s_(s) {}
  [[nodiscard]] std::string_view name() const noexcept override { return "stamp"; }
  void emit(const keel::kernel::TickContext&) noexcept override {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    s_.t_sample_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  }

 private:
  keel::kernel::OwnShip& s_;
};

double pct(std::vector<int64_t> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<size_t>(std::floor(p * static_cast<double>(v.size() - 1)));
  return static_cast<double>(v[i]) / 1000.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"keel-dds-latency: VehicleState publish-to-receive latency"};
  app.require_subcommand(1);
  uint32_t domain = 0;
  double rate = 200, duration = 10, timeout = 30;
  uint64_t count = 1000;
  bool raw = false;
  auto* pub = app.add_subcommand("pub", "Publish VehicleState from a Keel kernel");
  pub->add_option("--rate", rate, "Tick rate, Hz")->check(CLI::Range(10.0, 1000.0));
  pub->add_option("--duration", duration, "Seconds");
  pub->add_option("--domain", domain, "DDS domain id");
  pub->add_flag("--raw", raw, "Cyclone only: dds_write from one thread, no kernel or hand-off");
  auto* sub = app.add_subcommand("sub", "Receive and report latency");
  sub->add_option("--count", count, "Samples");
  sub->add_option("--timeout", timeout, "Seconds");
  sub->add_option("--domain", domain, "DDS domain id");
  keel::app::cli_conventions(app, "keel-dds-latency");
  if (const int rc = keel::app::parse_cli(app, argc, argv, "keel-dds-latency"); rc >= 0) return rc;

  if (*sub) {
    auto r = keel::net::dds::receive_vehicle_state_latency(domain, count, timeout);
    if (!r.error.empty()) {
      std::cerr << "keel-dds-latency: " << r.error << '\n';
      return 4;
    }
    nlohmann::ordered_json j;
    j["count"] = r.one_way_ns.size();
    j["p50_us"] = pct(r.one_way_ns, 0.5);
    j["p90_us"] = pct(r.one_way_ns, 0.9);
    j["p99_us"] = pct(r.one_way_ns, 0.99);
    j["max_us"] = pct(r.one_way_ns, 1.0);
    j["write_to_take_p50_us"] = pct(r.write_to_take_ns, 0.5);
    j["write_to_take_p90_us"] = pct(r.write_to_take_ns, 0.9);
    std::cout << j.dump() << std::endl;
    return r.one_way_ns.size() == count ? 0 : 1;
  }

  if (raw) {
    std::string err;
    const uint64_t n = keel::net::dds::publish_vehicle_state_raw(domain, rate, duration, err);
    if (!err.empty()) {
      std::cerr << "keel-dds-latency: " << err << '\n';
      return 4;
    }
    std::cout << "{\"raw\":true,\"written\":" << n << "}" << std::endl;
    return 0;
  }

  keel::kernel::MonotonicClock clock;
  keel::kernel::KernelConfig kc;
  kc.rate_hz = rate;
  kc.max_ticks = static_cast<uint64_t>(std::llround(duration * rate));
  keel::kernel::Kernel k(kc, clock);
  keel::kernel::OwnShip own;
  Stamp stamp(own);
  keel::net::dds::DdsConfig cfg;
  cfg.domain_id = domain;
  cfg.health_hz = 0;
  keel::net::dds::Feeds feeds;
  feeds.ownship = &own;
  std::string err;
  auto bridge = keel::net::dds::Bridge::create(cfg, feeds, rate, err);
  if (!bridge) {
    std::cerr << "keel-dds-latency: " << err << '\n';
    return 4;
  }
  k.add_component(&stamp);
  k.add_component(bridge.get());
  k.freeze();
  std::atomic<bool> stop{false};
  std::thread t([&] { k.run(stop); });
  t.join();
  bridge->stop();
  const auto s = bridge->stats();
  std::cout << "{\"ticks\":" << k.ticks() << ",\"written\":" << s.written[0]
            << ",\"allocs_after_freeze\":" << k.allocs_after_freeze().allocs << "}" << std::endl;
  return 0;
}
