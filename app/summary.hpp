// Non-RT reporting: the once-a-second status line, refusal events, the JSON summary, and
// check-config. Runs on the main thread, reading the kernel's status mailbox and event ring.
#pragma once

#include <cstdint>
#include <string>

#include "app/topology.hpp"
#include "config/toml_reader.hpp"
#include "kernel/kernel.hpp"

namespace keel::app {

class StatusPrinter {
 public:
  StatusPrinter(kernel::Kernel& k, bool quiet, const kernel::IoAlarms* alarms = nullptr)
      : k_(k), quiet_(quiet), alarms_(alarms) {}
  // Prints the status line when a wall-clock second has passed (or `final`), and any
  // queued refusal events (the first kEventsPerReason per reason, then a count).
  void poll(bool final);
  // True once the kernel thread has stopped ticking (it sets the stopped flag).
  [[nodiscard]] bool kernel_done() const noexcept;

 private:
  static constexpr uint64_t kEventsPerReason = 5;
  kernel::Kernel& k_;
  bool quiet_;
  const kernel::IoAlarms* alarms_;
  bool log_alarm_shown_ = false;
  uint64_t dis_alarms_shown_ = 0;
  int64_t dis_alarm_ns_ = -10'000'000'000;
  uint64_t deadline_misses_shown_ = 0;
  int64_t deadline_alarm_ns_ = -5'000'000'000;
  int64_t last_print_ns_ = 0;
  uint64_t last_events_shown_[kernel::Rejections::kMaxReasons]{};
};

// The summary object: ticks, sim_time_s, rate_hz, overruns, max_lateness_us,
// allocs_after_freeze, inputs, rejected {reason: count}, state_hash, and the fields
// later parts add. Names are stable (other tools parse them).
std::string summary_json(Topology& topo);
// The sensors' figures as JSON (the summary's `sensors`); with `history`, every kept
// observation of every tracker (keel batch --sensors-out FILE, read by tools/tma-plot).
std::string sensors_json(Topology& topo, bool history);

// One status line (also used for the final line so it matches the summary).
std::string status_line(const kernel::StatusSnapshot& s);

// Validates a file by its kind (run configuration, vehicle, scenario, crew configuration, key
// file, sensors, torpedo, missile or mission file). Returns the kind.
std::string check_file(const std::string& path, const std::string& text, config::FileBundle& files,
                       config::Diagnostics& diag);

}  // namespace keel::app
