// The demo crew wired into a run (`keel run --demo`, `keel batch --demo`): the three scripted
// consoles of panels_can/crew_demo.hpp on the console CAN bus.
//
//  - Live (DemoCrewRunner): its own thread, its own port on the in-process CAN bus Keel's
//    CanBus is attached to ([can] bus = "inproc:NAME"), on the real clock: the frames cross
//    the bus exactly as a physical console's do. Optionally a cannelloni gateway on the same
//    thread forwards every frame between that bus and a UDP tunnel, so a person can join the
//    crew with keel-console (a console of their own, or relieving one of the three).
//  - Batch (DemoCrewSource): the same crew fed to the kernel in the drain phase on the
//    simulated clock (an InputSource of kCanFrame inputs) and given the master-state frames
//    the kernel sends (a CanTx), so the demo is also a deterministic, fast regression run.
// In both, every frame is an input: logged, and `keel replay` of the log gives the same
// state_hash.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hal/can/can_bus.hpp"
#include "hal/can/can_port.hpp"
#include "kernel/input.hpp"
#include "panels_can/crew_demo.hpp"

namespace keel::app {

struct DemoSetup {
  std::vector<kernel::crew::StationKey> keys;  // stations 1..3 (the key file the run loads)
  std::string gateway;                         // "" or a cannelloni spec for keel-console
};

class DemoCrewSource final : public kernel::InputSource, public hal::CanTx {
 public:
  DemoCrewSource(const DemoSetup& setup, const std::array<double, 9>& eot_speeds_kn, std::string& error);
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  void poll(uint64_t tick, int64_t sim_time_ns, kernel::InputBatch& batch) noexcept override;
  bool transmit(const hal::CanFrame& f) noexcept override;
  void flush() noexcept override {}
  [[nodiscard]] const panels_can::DemoCrew& crew() const noexcept { return crew_; }

 private:
  panels_can::DemoCrew crew_;
  std::array<hal::CanFrame, 256> rx_{};  // master-state frames for the consoles
  size_t rx_count_ = 0;
  bool ok_ = false;
};

class DemoCrewRunner {
 public:
  // `bus_spec`: Keel's [can] bus (must be inproc). Configure phase; nullptr and `error`.
  static std::unique_ptr<DemoCrewRunner> create(const DemoSetup& setup, const std::string& bus_spec,
                                                const std::array<double, 9>& eot_speeds_kn, std::string& error);
  ~DemoCrewRunner();
  void start();
  void stop();
  // Script steps carried out so far (panels_can::demo_script()).
  [[nodiscard]] size_t steps_done() const noexcept { return steps_done_.load(std::memory_order_acquire); }
  [[nodiscard]] bool gateway_open() const noexcept { return gateway_ != nullptr; }
  [[nodiscard]] const std::string& gateway_note() const noexcept { return gateway_note_; }
  [[nodiscard]] uint64_t frames_sent() const noexcept { return sent_.load(std::memory_order_relaxed); }
  [[nodiscard]] uint64_t gateway_frames() const noexcept { return gw_frames_.load(std::memory_order_relaxed); }

 private:
  DemoCrewRunner() = default;
  void run();
  panels_can::DemoCrew crew_;
  std::unique_ptr<hal::CanPort> port_;     // the crew's node on the bus
  std::unique_ptr<hal::CanPort> bridge_;   // the gateway's node on the bus
  std::unique_ptr<hal::CanPort> gateway_;  // the cannelloni tunnel
  std::string gateway_note_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<size_t> steps_done_{0};
  std::atomic<uint64_t> sent_{0};
  std::atomic<uint64_t> gw_frames_{0};
};

}  // namespace keel::app
