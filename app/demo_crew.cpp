#include "app/demo_crew.hpp"

#include <chrono>

namespace keel::app {

// --- batch: on the simulated clock, in the kernel thread ----------------------------------

DemoCrewSource::DemoCrewSource(const DemoSetup& setup, const std::array<double, 9>& eot_speeds_kn,
                               std::string& error) {
  ok_ = crew_.configure(setup.keys, eot_speeds_kn, error);
}

void DemoCrewSource::poll(uint64_t /*tick*/, int64_t sim_time_ns, kernel::InputBatch& batch) noexcept {
  const int64_t now_ms = sim_time_ns / 1'000'000;
  for (size_t i = 0; i < rx_count_; ++i) crew_.on_frame(rx_[i], now_ms);
  rx_count_ = 0;
  std::array<hal::CanFrame, panels_can::DemoCrew::kMaxOut> out{};
  const size_t n = crew_.poll(now_ms, out);
  std::array<uint8_t, hal::kCanWireMax> w{};
  for (size_t i = 0; i < n; ++i) {
    const size_t len = hal::to_wire(out[i], w);
    if (len > 0) (void)batch.push(kernel::InputKind::kCanFrame, 0, sim_time_ns, {w.data(), len});
  }
}

bool DemoCrewSource::transmit(const hal::CanFrame& f) noexcept {
  if (rx_count_ >= rx_.size()) return false;
  rx_[rx_count_++] = f;
  return true;
}

// --- live: its own thread, on the real clock, over the in-process bus ---------------------

std::unique_ptr<DemoCrewRunner> DemoCrewRunner::create(const DemoSetup& setup, const std::string& bus_spec,
                                                       const std::array<double, 9>& eot_speeds_kn,
                                                       std::string& error) {
  hal::CanSpec spec;
  if (!hal::parse_can_spec(bus_spec, spec, error)) return nullptr;
  if (spec.kind != hal::CanSpec::Kind::kInproc) {
    error = "the demo crew needs the in-process bus ([can] bus = \"inproc:NAME\"), not " + bus_spec;
    return nullptr;
  }
  std::unique_ptr<DemoCrewRunner> r(new DemoCrewRunner());
  if (!r->crew_.configure(setup.keys, eot_speeds_kn, error)) return nullptr;
  hal::CanPortConfig pc;  // no filters: the consoles read every master-state frame
  r->port_ = hal::make_can_port(spec);
  if (!r->port_->open(pc, error)) return nullptr;
  if (!setup.gateway.empty()) {
    hal::CanSpec gs;
    std::string gerr;
    if (!hal::parse_can_spec(setup.gateway, gs, gerr) || gs.kind != hal::CanSpec::Kind::kCannelloni) {
      error = "demo gateway: " + (gerr.empty() ? setup.gateway + " is not a cannelloni spec" : gerr);
      return nullptr;
    }
    auto gw = hal::make_can_port(gs);
    auto bridge = hal::make_can_port(spec);
    if (gw->open(pc, gerr) && bridge->open(pc, gerr)) {
      r->gateway_ = std::move(gw);
      r->bridge_ = std::move(bridge);
    } else {
      r->gateway_note_ = "no keel-console gateway (" + gerr + ")";  // the demo runs without it
    }
  }
  return r;
}

DemoCrewRunner::~DemoCrewRunner() { stop(); }

void DemoCrewRunner::start() { thread_ = std::thread([this] { run(); }); }

void DemoCrewRunner::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void DemoCrewRunner::run() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::array<hal::RxFrame, 64> rx{};
  std::array<hal::CanFrame, panels_can::DemoCrew::kMaxOut> out{};
  std::array<hal::CanFrame, 64> fwd{};
  while (!stop_.load(std::memory_order_relaxed)) {
    const int64_t now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(clock::now() - t0).count();
    for (size_t n; (n = port_->receive(rx)) > 0;) {
      for (size_t i = 0; i < n; ++i) crew_.on_frame(rx[i].frame, now_ms);
    }
    const size_t n = crew_.poll(now_ms, out);
    size_t sent = 0;
    while (sent < n) {
      const size_t k = port_->send(std::span<const hal::CanFrame>(out.data() + sent, n - sent));
      if (k == 0) break;  // the bus refuses (full): these frames are lost, as on a real bus
      sent += k;
    }
    sent_.fetch_add(sent, std::memory_order_relaxed);
    steps_done_.store(crew_.steps_done(), std::memory_order_release);
    if (gateway_) {  // bus <-> tunnel, both ways, every frame
      for (size_t m; (m = bridge_->receive(rx)) > 0;) {
        for (size_t i = 0; i < m; ++i) fwd[i] = rx[i].frame;
        (void)gateway_->send(std::span<const hal::CanFrame>(fwd.data(), m));
      }
      for (size_t m; (m = gateway_->receive(rx)) > 0;) {
        for (size_t i = 0; i < m; ++i) fwd[i] = rx[i].frame;
        (void)bridge_->send(std::span<const hal::CanFrame>(fwd.data(), m));
        gw_frames_.fetch_add(m, std::memory_order_relaxed);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace keel::app
