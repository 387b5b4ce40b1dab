// The topology: the one place that knows every concrete part of a Keel run and wires
// them, in tick order, into the kernel (F Prime's topology file). The CLI and the
// integration tests both build runs through it.
//
// Modes: kLive (real clock, real I/O), kBatch (simulated clock, scenario inputs, as fast
// as possible), kReplay (simulated clock, inputs from an input log, no I/O).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "app/csv_writer.hpp"
#include "app/tracks_writer.hpp"
#include "app/demo_crew.hpp"
#include "app/run_config.hpp"
#include "config/scenario.hpp"
#include "config/toml_reader.hpp"
#include "dynamics/waves.hpp"
#include "hal/realtime.hpp"
#include "kernel/clock.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/crew/arbiter.hpp"
#include "kernel/input_log.hpp"
#include "kernel/kernel.hpp"
#include "kernel/ownship.hpp"
#include "kernel/vehicle.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/can/can_replay.hpp"

namespace keel::net::dis {
class DisComponent;
class DisContacts;
class DisWeapons;
class UdpTransport;
}  // namespace keel::net::dis
#include "kernel/sensors/sensors.hpp"
#include "kernel/weapons/weapons.hpp"
#include "net/dds/bridge.hpp"
#include "panels_can/consoles.hpp"

namespace keel::app {

class ScenarioContacts;

enum class Mode { kLive, kBatch, kReplay };

struct RunOptions {
  Mode mode = Mode::kLive;
  uint64_t max_ticks = 0;        // 0: until stopped (live) or until the inputs end
  int64_t max_sim_time_ns = 0;   // 0: no limit; live --duration (simulated time: frozen ticks do not count)
  std::string log_path;          // record an input log here ("" = none)
  const kernel::InputLog* replay = nullptr;  // kReplay: the log to re-run
  const config::Scenario* scenario = nullptr;  // kBatch, kLive: timed inputs from a scenario file
  std::string csv_path;                        // kBatch: own-ship CSV output ("" = none)
  double csv_interval_s = 0;                   // 0: a row every tick
  bool csv_forces = false;                     // kBatch --forces: force columns in the CSV
  std::string tracks_path;                     // kBatch: weapon and contact tracks CSV ("" = none)
  const DemoSetup* demo = nullptr;             // kLive, kBatch: the demo crew on the CAN bus
};

class Topology {
 public:
  // Configure phase: builds every part. Problems go to `diag` (nullptr returned).
  static std::unique_ptr<Topology> build(const RunConfig& cfg, const RunOptions& opt,
                                         config::FileBundle& files, config::Diagnostics& diag);
  ~Topology();

  kernel::Kernel& kernel() noexcept { return *kernel_; }
  kernel::Clock& clock() noexcept { return *clock_; }
  kernel::InputLogWriter* log() noexcept { return log_.get(); }
  // I/O alarms (input log write failure): shown, never hashed.
  const kernel::IoAlarms& io_alarms() const noexcept { return io_alarms_; }
  kernel::ReplayVerifier* verifier() noexcept { return verifier_.get(); }
  // DIS (nullptr when [dis] enabled = false); its transport exists in live runs only.
  net::dis::DisComponent* dis() noexcept { return dis_; }
  net::dis::UdpTransport* dis_transport() noexcept { return dis_transport_.get(); }
  const RunConfig& config() const noexcept { return cfg_; }
  // Shared state: every control position (written by crew, read by the vehicle, CAN, DDS)
  // and own-ship (written by the vehicle, read by crew, DIS, DDS).
  kernel::ControlState& controls() noexcept { return controls_; }
  kernel::OwnShip& ownship() noexcept { return ownship_; }
  // The sea surface ([sea]): the wave field the vehicle floats in (and sensors look through).
  [[nodiscard]] const dynamics::WaveField& waves() const noexcept { return waves_; }
  // The crew arbiter (roles, authentication, master state, autohelm).
  kernel::crew::Arbiter& crew() noexcept { return *crew_; }
  net::dds::Bridge* dds() noexcept { return dds_.get(); }
  kernel::Vehicle* vehicle() noexcept { return vehicle_.get(); }
  CsvWriter* csv() noexcept { return csv_.get(); }
  TracksWriter* tracks() noexcept { return tracks_.get(); }
  // Periscope, sonar, trackers, target motion analysis (nullptr when [sensors] enabled = false).
  kernel::sensors::SensorsComponent* sensors() noexcept { return sensors_; }
  // Tubes, torpedoes, missiles (nullptr without the vehicle's [weapons] or with [weapons] enabled = false).
  kernel::weapons::WeaponsComponent* weapons() noexcept { return weapons_; }
  // The scenario's [[contacts]] (nullptr when none, and in replays).
  ScenarioContacts* scenario_contacts() noexcept { return scenario_contacts_; }
  // CAN: the console bus (live with [can] bus set), the candump replay, the decoder.
  hal::CanBus* can_bus() noexcept { return can_bus_.get(); }
  hal::CandumpReplaySource* can_replay() noexcept { return can_replay_.get(); }
  panels_can::CanConsoles& can() noexcept { return *can_; }
  panels_can::CanMasterOut& can_out() noexcept { return *can_out_; }
  // The demo crew (app/demo_crew.hpp): its thread in live runs, its source in batch runs.
  DemoCrewRunner* demo_runner() noexcept { return demo_runner_.get(); }
  DemoCrewSource* demo_source() noexcept { return demo_source_.get(); }
  // What the real-time set-up got (live runs), for the summary.
  std::optional<hal::RealtimeResult> realtime;
  // From main() to the kernel thread entering its loop (CLOCK_MONOTONIC), for the summary.
  double startup_ms = 0;

  // Calls every component's freeze(): the end of the configure phase.
  void freeze();
  void run(const std::atomic<bool>& stop) noexcept {
    kernel_->run(stop);
    if (demo_runner_) demo_runner_->stop();
    if (can_bus_) can_bus_->stop();  // send what is queued, join the CAN I/O thread
    if (dds_) dds_->stop();  // flush and join the DDS I/O threads before the summary
  }

 private:
  Topology() = default;
  // Declared first, destroyed last: the log writer, DDS bridge and crew hold pointers to it.
  kernel::IoAlarms io_alarms_;
  RunConfig cfg_;
  RunOptions opt_;
  std::unique_ptr<kernel::Clock> clock_;
  std::unique_ptr<kernel::Kernel> kernel_;
  std::unique_ptr<kernel::InputLogWriter> log_;
  std::unique_ptr<kernel::ReplaySource> replay_source_;
  std::unique_ptr<kernel::ReplayVerifier> verifier_;
  kernel::ControlState controls_;
  kernel::OwnShip ownship_;
  dynamics::WaveField waves_;  // calm unless [sea] state > 0
  std::unique_ptr<kernel::crew::Arbiter> crew_;
  std::unique_ptr<kernel::Vehicle> vehicle_;  // own ship: actuate + step, fills ownship_
  std::unique_ptr<CsvWriter> csv_;            // batch --out: emits after everything else
  std::unique_ptr<TracksWriter> tracks_;      // batch --tracks: beside the CSV, same interval
  std::vector<std::unique_ptr<kernel::Component>> components_;
  std::vector<std::unique_ptr<kernel::InputSource>> sources_;
  std::unique_ptr<hal::CanBus> can_bus_;
  std::unique_ptr<hal::CandumpReplaySource> can_replay_;
  std::unique_ptr<panels_can::CanConsoles> can_;
  std::unique_ptr<panels_can::CanMasterOut> can_out_;
  std::unique_ptr<DemoCrewRunner> demo_runner_;
  std::unique_ptr<DemoCrewSource> demo_source_;
  net::dis::DisComponent* dis_ = nullptr;                   // owned by components_
  std::unique_ptr<net::dis::UdpTransport> dis_transport_;  // outlives the kernel's use of it
  std::unique_ptr<net::dis::DisContacts> contacts_;         // the DIS table as the sensors' contact list
  kernel::sensors::SensorsComponent* sensors_ = nullptr;    // owned by components_
  std::unique_ptr<net::dis::DisWeapons> weapons_net_;       // the DIS component as the weapons' network
  kernel::weapons::WeaponsComponent* weapons_ = nullptr;    // owned by components_
  ScenarioContacts* scenario_contacts_ = nullptr;     // owned by sources_
  std::unique_ptr<net::dds::Bridge> dds_;  // live mode with [dds] enabled: source and last component
};

}  // namespace keel::app
