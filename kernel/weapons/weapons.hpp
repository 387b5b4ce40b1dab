// The weapons component ("weapons"): torpedo tubes and the stowed load, the torpedo data
// computer, and every weapon in flight (heavyweight torpedoes, Harpoon, Tomahawk), in the
// step phase after the vehicle (own ship), DIS (contacts dead-reckoned to this tick) and
// the sensors (their sent solution).
//
// Rate: every tick. Budget: tube orders O(1); each weapon in flight one pass over the
// contact list per tick (seeker, fuse); 32 in flight against 16 contacts stay far inside a
// 50 Hz tick (make bench: weapons_32_in_flight).
// Inputs (read in step):
//  - kernel::ControlState: tube (the selected tube, 1-based), load_weapon, tube_load,
//    tube_flood, tube_door_open, tube_door_shut (events on the selected tube); torpedo_course_deg,
//    torpedo_depth_m, torpedo_speed_kn, torpedo_aim (gyro: the ordered course; tdc: the
//    TDC's), torpedo_fire; tdc_bearing_deg, tdc_range_m, tdc_course_deg, tdc_speed_kn and
//    tdc_enter (a target solution by order: bearing and range from the own ship now);
//    harpoon_bearing_deg, harpoon_launch; tomahawk_mission, tomahawk_launch.
//  - the sensors' sent solution (solution_send on the OOD's panel) replaces the TDC's.
//  - kernel::OwnShip (position, heading, speed, depth, turn rate); the contact list.
//  - the crew: who holds the Weapons Officer's role (no holder: launches refused).
// Outputs:
//  - readout(): WeaponsReadout for the master state (crew copies it in emit).
//  - through WeaponsNet: a Fire PDU at every launch, Entity State PDUs of each weapon in
//    flight every es_interval_s, a Detonation PDU at its end (entity impact, detonation at
//    a land target, none/dud at the end of a torpedo run, water impact of a missile).
//  - ContactDamage::destroyed() for a contact within a warhead's lethal radius.
//  - detonations(), launches(): the logs the JSON summary reports.
//  - Refusals (readout.hpp's Refusal, each a registered reason, counted with the tube
//    number as subject).
// State hash: tubes, load, solution, every weapon in the pool, counts, logs' lengths.
// Run phase: no allocation, no blocking, no exceptions, no text.
#pragma once

#include <array>
#include <cstdint>

#include "kernel/component.hpp"
#include "kernel/contacts.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/ownship.hpp"
#include "kernel/rejections.hpp"
#include "kernel/weapons/readout.hpp"
#include "kernel/weapons/target_solution.hpp"
#include "kernel/weapons/weapons_config.hpp"
#include "kernel/weapons/weapons_net.hpp"

namespace keel::kernel::sensors {
class SensorsComponent;
}
namespace keel::kernel::crew {
class Arbiter;
}

namespace keel::kernel::weapons {

enum class Phase : uint8_t {
  kNone = 0,
  kRunOut,      // torpedo: to its gyro course and depth, until enabled
  kSearch,      // torpedo: enabled, snaking for a contact in the seeker's cone
  kHome,        // torpedo: homing on the contact it acquired
  kEject,       // missile: the capsule rises from the tube to the surface
  kBroach,      // missile: capsule broaches, nose cap off, motor ignites
  kBooster,     // missile: booster burn, climb out
  kTransition,  // missile: wings and inlet out, sustainer, descent to cruise altitude
  kCruise,      // missile: Harpoon sea-skimming on its bearing; Tomahawk flying its waypoints
  kTerminal,    // missile: seeker locked (Harpoon) / terminal dive (Tomahawk)
  kCount
};
inline constexpr size_t kPhaseCount = static_cast<size_t>(Phase::kCount);
inline constexpr std::array<std::string_view, kPhaseCount> kPhaseNames{
    "none",   "run_out", "search",     "home",   "eject",
    "broach", "booster", "transition", "cruise", "terminal"};

struct Weapon {
  bool active = false;
  WeaponKind kind = WeaponKind::kNone;
  Phase phase = Phase::kNone;
  uint8_t tube = 0;   // 1-based
  bool wire = false;  // torpedo: guidance wire connected
  bool has_target = false;
  uint8_t mission = 0;  // Tomahawk: mission index + 1
  uint8_t next_wp = 0;  // Tomahawk: the waypoint flown to
  NetEntity id{};
  NetEntity target{};
  uint16_t event = 0;
  uint16_t launch_index = 0;  // into the launch log
  double north_m = 0, east_m = 0, up_m = 0;
  double heading_rad = 0, speed_mps = 0, vel_up_mps = 0;
  double ordered_course_rad = 0, ordered_depth_m = 0;
  double base_course_rad = 0;  // torpedo search / Harpoon bearing
  double run_m = 0, range_m = 0;
  double start_north_m = 0, start_east_m = 0;
  double last_tgt_north_m = 0,
         last_tgt_east_m = 0;  // torpedo: where the homed contact was last seen
  int64_t t_launch_ns = 0, t_phase_ns = 0, next_es_ns = 0;
  double wire_course_ctl = 0, wire_depth_ctl = 0;  // control values the wire last passed on
  double wp_best_m = 1e300;                        // closest approach to next_wp so far
  void hash(StateHasher& h) const noexcept;
};

struct DetonationRecord {
  int64_t t_ns = 0;
  WeaponKind kind = WeaponKind::kNone;
  DetonationResult result = DetonationResult::kDud;
  uint8_t tube = 0;
  NetEntity target{};
  std::array<char, 12> marking{};  // the target's, when a contact
  double miss_m = 0;               // to the target (contact or mission target); 0 unknown
  double north_m = 0, east_m = 0, up_m = 0;
  uint16_t launch_index = 0;
};

struct LaunchRecord {
  int64_t t_ns = 0;
  WeaponKind kind = WeaponKind::kNone;
  uint8_t tube = 0;
  uint8_t mission = 0;
  NetEntity id{};
  uint16_t event = 0;
  double course_deg = 0;                          // torpedo gyro course / Harpoon bearing
  std::array<int64_t, kPhaseCount> phase_t_ns{};  // start of each phase, -1 never reached
  std::array<double, kMaxWaypoints> wp_miss_m{};  // Tomahawk: closest approach per waypoint
  uint8_t wp_reached = 0;
  bool ended = false;
};

class WeaponsComponent final : public Component {
 public:
  static constexpr size_t kLogCapacity = 256;
  // Configure phase. `contacts`, `damage`, `net`, `sensors`, `crew` may be null.
  WeaponsComponent(const WeaponsConfig& cfg, const ControlState& controls, const OwnShip& own,
                   const ContactList* contacts, ContactDamage* damage, WeaponsNet* net,
                   const sensors::SensorsComponent* sensors, const crew::Arbiter* crew,
                   Rejections& rejections);

  [[nodiscard]] std::string_view name() const noexcept override { return "weapons"; }
  void step(const TickContext& ctx) noexcept override;
  void hash_state(StateHasher& h) const noexcept override;
  void status(StatusFigures& out) const noexcept override;

  [[nodiscard]] const WeaponsReadout& readout() const noexcept { return readout_; }
  [[nodiscard]] const WeaponsConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] TubeState tube_state(size_t tube_1) const noexcept {
    return tubes_[tube_1 - 1].state;
  }
  [[nodiscard]] const TargetSolution& solution() const noexcept { return solution_; }
  [[nodiscard]] const FireControl& fire_control() const noexcept { return fc_; }
  [[nodiscard]] const std::array<Weapon, kPoolSize>& pool() const noexcept { return pool_; }
  [[nodiscard]] size_t in_flight() const noexcept { return in_flight_; }
  [[nodiscard]] uint64_t launched() const noexcept { return launched_; }
  [[nodiscard]] uint64_t refusals(Refusal r) const noexcept {
    return refused_[static_cast<size_t>(r)];
  }
  [[nodiscard]] size_t detonation_count() const noexcept { return det_count_; }
  [[nodiscard]] const DetonationRecord& detonation(size_t i) const noexcept { return dets_[i]; }
  [[nodiscard]] size_t launch_count() const noexcept { return launch_count_; }
  [[nodiscard]] const LaunchRecord& launch(size_t i) const noexcept { return launches_[i]; }
  [[nodiscard]] uint64_t own_hits() const noexcept { return own_hits_; }
  [[nodiscard]] uint64_t remote_detonations() const noexcept { return remote_dets_; }
  [[nodiscard]] uint64_t wires_cut() const noexcept { return wires_cut_; }

  // Tests and the bench: launch a weapon directly (no tube), as a tube would.
  bool launch_free(WeaponKind kind, double course_rad, double depth_m, double speed_mps,
                   uint8_t mission, const TickContext& ctx) noexcept;

 private:
  struct Tube {
    TubeState state = TubeState::kEmpty;
    WeaponKind weapon = WeaponKind::kNone;
    int64_t until_ns = 0;  // end of the current transition
  };
  void refuse(Refusal r, uint8_t tube, uint64_t tick, std::string_view detail) noexcept;
  void tube_orders(const TickContext& ctx, int64_t t_ns) noexcept;
  void tube_timers(int64_t t_ns) noexcept;
  void take_solutions(const TickContext& ctx, int64_t t_ns) noexcept;
  void fire_orders(const TickContext& ctx, int64_t t_ns) noexcept;
  bool check_launch(WeaponKind kind, uint8_t tube, uint64_t tick) noexcept;
  bool launch(WeaponKind kind, uint8_t tube, double course_rad, double depth_m, double speed_mps,
              uint8_t mission, int64_t t_ns) noexcept;
  void step_weapon(Weapon& w, double dt_s, int64_t t_ns) noexcept;
  void step_torpedo(Weapon& w, double dt_s, int64_t t_ns) noexcept;
  void step_missile(Weapon& w, double dt_s, int64_t t_ns) noexcept;
  void enter_phase(Weapon& w, Phase p, int64_t t_ns) noexcept;
  // Fuse: the nearest live contact within `radius_m` of the segment flown this tick.
  bool fuse(Weapon& w, double prev_n, double prev_e, double prev_up, double radius_m,
            int64_t t_ns) noexcept;
  void end_weapon(Weapon& w, DetonationResult r, const Contact* hit, double miss_m,
                  int64_t t_ns) noexcept;
  [[nodiscard]] WeaponPose pose(const Weapon& w) const noexcept;
  [[nodiscard]] double torpedo_speed(double ordered_mps, double* range_m) const noexcept;
  void remote_detonations_in(int64_t t_ns, uint64_t tick) noexcept;
  void fill_readout(int64_t t_ns) noexcept;
  [[nodiscard]] NetEntity nearest_contact_to(double north_m, double east_m,
                                             double within_m) const noexcept;

  WeaponsConfig cfg_;
  const ControlState& controls_;
  const OwnShip& own_;
  const ContactList* contacts_;
  ContactDamage* damage_;
  WeaponsNet* net_;
  const sensors::SensorsComponent* sensors_;
  const crew::Arbiter* crew_;
  Rejections& rej_;
  std::array<ReasonId, kRefusalCount> reason_{};
  std::array<uint64_t, kRefusalCount> refused_{};
  Refusal last_refusal_ = Refusal::kNone;
  std::array<Tube, kMaxTubes> tubes_{};
  std::array<uint16_t, kWeaponKinds> stowed_{};
  std::array<Weapon, kPoolSize> pool_{};
  size_t in_flight_ = 0;
  uint64_t launched_ = 0, hits_ = 0, dets_total_ = 0;
  uint16_t next_entity_ = 0;
  std::array<double, kFieldCount> last_ctl_{};  // events: rising edges
  uint64_t sensors_sent_seen_ = 0;
  TargetSolution solution_{};
  FireControl fc_{};
  std::array<DetonationRecord, kLogCapacity> dets_{};
  size_t det_count_ = 0;
  std::array<LaunchRecord, kLogCapacity> launches_{};
  size_t launch_count_ = 0;
  uint64_t own_hits_ = 0, remote_dets_ = 0, wires_cut_ = 0;
  uint8_t own_damage_ = 0;
  int64_t wire_alarm_until_ns_ = 0;
  double own_heading_prev_ = 0;
  double own_turn_rps_ = 0;
  bool have_prev_heading_ = false;
  WeaponsReadout readout_{};
};

}  // namespace keel::kernel::weapons
