// The sensors component ("sensors"): periscope, passive sonar, trackers and target motion
// analysis, in the step phase after the vehicle (own ship) and DIS (the contact list,
// dead-reckoned to this tick).
//
// Rate: every tick. Budget: the periscope every tick (O(1)); a mark, a sonar interval and
// a waterfall row are one pass over the contact list each; one TMA solve (one tracker,
// <= kHistory observations x kTmaMaxIterations) every solve_interval_s.
// Inputs (all read in step):
//  - kernel::ControlState: periscope (raise/lower), periscope_azimuth_deg (relative),
//    periscope_elevation_deg, periscope_zoom (low/high), periscope_mark (event: a rising
//    edge marks), stadimeter_height_m (0: the type table's masthead height), tma_tracker
//    (the tracker whose solution is shown; 0: the tracker of the last mark, else the first),
//    solution_send (event: the shown solution goes to fire control).
//  - kernel::OwnShip (t_sample_ns, NED position, heading, speed); the wave field (the head,
//    contacts' mastheads, ambient noise by sea state).
//  - kernel::ContactList (kernel/contacts.hpp: the DIS component's contact list).
// Outputs:
//  - readout(): SensorReadout for the master state (crew copies it in emit).
//  - trackers(), solution(), sent_solution() (fire control's target solution input).
//  - waterfall rows (sonar.hpp: kWaterfallBins levels every waterfall_interval_s, with their
//    own error stream) into a LatestRing per reader (add_waterfall_reader(), configure
//    phase; the DDS bridge's dds-pub pops it). Computed only when there is a reader; without
//    one the row schedule and error stream advance identically (the state hash does not
//    depend on whether a reader is attached).
//  - Refusals, counted by reason (Rejections): a mark that cannot be made
//    (periscope.mast_not_raised, .head_under, .outside_fov, .hidden_by_sea,
//    .beyond_horizon, .beyond_visibility; subject: the contact's entity number or 0), a
//    solution sent without a converged one (tma.no_solution), a contact with every tracker
//    taken (sensors.trackers_full).
// State hash: mast and optics, the error generators, every observation (a running digest),
// counts, the current and the sent solution.
// Run phase: no allocation, no blocking, no exceptions, no text.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "kernel/component.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/ownship.hpp"
#include "kernel/rejections.hpp"
#include "kernel/sensors/contacts.hpp"
#include "kernel/sensors/observation.hpp"
#include "kernel/sensors/periscope.hpp"
#include "kernel/sensors/readout.hpp"
#include "kernel/sensors/rng.hpp"
#include "kernel/sensors/sensors_config.hpp"
#include "kernel/sensors/sonar.hpp"
#include "kernel/sensors/tma.hpp"
#include "kernel/spsc_ring.hpp"

namespace keel::kernel::sensors {

using WaterfallRing = LatestRing<WaterfallRow, 8>;

class SensorsComponent final : public Component {
 public:
  static constexpr size_t kMaxWaterfallReaders = 2;
  // The waterfall's error stream: the sensors seed with these bits flipped ("WATERFAL").
  static constexpr uint64_t kWaterfallSeedSalt = 0x5741'5445'5246'414CULL;
  // Configure phase. `contacts` may be null (no DIS: nothing to see); `waves` is the run's
  // sea (dynamics/waves.hpp; a calm WaveField when [sea] state = 0) and must outlive this.
  SensorsComponent(const SensorsConfig& cfg, const ControlState& controls, const OwnShip& own,
                   const kernel::ContactList* contacts, const dynamics::WaveField& waves, Rejections& rejections);

  WaterfallRing* add_waterfall_reader();

  [[nodiscard]] std::string_view name() const noexcept override { return "sensors"; }
  void step(const TickContext& ctx) noexcept override;
  void hash_state(StateHasher& h) const noexcept override;
  void status(StatusFigures& out) const noexcept override;

  [[nodiscard]] const SensorReadout& readout() const noexcept { return readout_; }
  [[nodiscard]] const Periscope& periscope() const noexcept { return periscope_; }
  [[nodiscard]] const Sonar& sonar() const noexcept { return sonar_; }
  [[nodiscard]] const TrackerTable& trackers() const noexcept { return *trackers_; }
  [[nodiscard]] const TmaSolution& solution() const noexcept { return solution_; }
  // The last solution sent to fire control (valid = false until one is sent).
  [[nodiscard]] const TmaSolution& sent_solution() const noexcept { return sent_; }
  [[nodiscard]] uint64_t sent_count() const noexcept { return sent_count_; }
  [[nodiscard]] uint64_t marks() const noexcept { return marks_; }
  [[nodiscard]] uint64_t mark_refusals() const noexcept { return mark_refusals_; }
  [[nodiscard]] uint64_t refusals(Sight s) const noexcept { return refused_by_sight_[static_cast<size_t>(s)]; }
  [[nodiscard]] const Observation& last_mark() const noexcept { return last_mark_; }
  [[nodiscard]] const SensorsConfig& config() const noexcept { return cfg_; }

 private:
  void do_mark(int64_t t_ns, uint64_t tick) noexcept;
  [[nodiscard]] uint8_t shown_tracker() const noexcept;
  void fill_readout() noexcept;

  SensorsConfig cfg_;
  const ControlState& controls_;
  const OwnShip& own_;
  const kernel::ContactList* contacts_;
  Rejections& rej_;
  Periscope periscope_;
  Sonar sonar_;
  std::unique_ptr<TrackerTable> trackers_;
  Rng rng_;
  Rng waterfall_rng_;  // the waterfall rows' noise only (never the observations' errors)
  std::array<ReasonId, kSightCount> sight_reason_{};
  ReasonId r_no_solution_ = 0, r_trackers_full_ = 0;
  double last_mark_ctl_ = 0, last_send_ctl_ = 0;
  uint64_t marks_ = 0, mark_refusals_ = 0;
  std::array<uint64_t, kSightCount> refused_by_sight_{};
  uint8_t last_refusal_ = 0;
  Observation last_mark_{};
  uint64_t trackers_full_seen_ = 0;
  int64_t next_solve_ns_ = 0;
  int64_t last_solve_ns_ = INT64_MIN / 2;
  TmaSolution solution_{};
  TmaSolution sent_{};
  uint64_t sent_count_ = 0;
  uint32_t in_view_ = 0;
  SensorReadout readout_{};
  WaterfallRow row_{};
  std::array<std::unique_ptr<WaterfallRing>, kMaxWaterfallReaders> rings_{};
  size_t ring_count_ = 0;
};

}  // namespace keel::kernel::sensors
