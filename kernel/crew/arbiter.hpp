// The crew arbiter: stations, role claims, field-level authority, authentication, the
// autohelm and the master state. A kernel::Component named "crew".
//
// Rate: every tick. Budget: O(inputs + stations) per tick, a few microseconds; one CMAC per
// authenticated input (two for a refused CAN classic frame).
//
// Inputs (decoded in the kernel thread, so replays reproduce every decision):
//  - kControlInput: crew wire v1 (network panels, scenario stations): authenticated with the
//    station's key (verify_full), then handled as below.
//  - kOrder v1, kClaim v1: scenario/CLI, station 0 only (refused as crew.unauthenticated from
//    any other station unless bench mode).
//  - kFault v1 (other fault types belong to other parts: ignored here):
//    silence_station N: every later input from N is dropped (crew.silenced), as if
//    its link were cut; its heartbeat then times out on the simulated clock.
//  - submit(): messages other transports (CAN) decoded and verified in their own on_input.
// Outputs:
//  - kernel::ControlState (the topology's, shared with the vehicle): every control position.
//  - MasterState every tick (emit phase) via master() (Mailbox) and master rings.
//
// Rules (issue 4):
//  - Claims, releases and assignments queued during a tick take effect at that tick's
//    arbitrate phase, before its control inputs, in the order (station id, counter or
//    arrival): two stations racing for a free role in one tick: the lower id wins, live
//    and in every replay. A claim on a held role is refused naming the holder
//    (crew.role_held) unless the holder is station 0 (the scenario station always stands
//    relieved) or lost; it stays pending for relief_timeout_s (default 5 s), and if the
//    holder releases the role meanwhile it passes straight to the claimant (a relief: no
//    tick without a holder). A pending request is never granted after it expired (counted:
//    reliefs_expired), and a later claim by another station does not displace a pending
//    one (the first to ask is relieved first; the same station asking again renews its
//    request). A relief granted names who asked and when (last_relief). The station
//    holding OOD may assign any role to any station (kAssign).
//  - A station whose last authenticated message is older than heartbeat_timeout_s is lost:
//    its roles are freed, the console-lost alarm is raised.
//  - A control input labelled role R from station S: refused whole (crew.not_holder)
//    unless S holds R; each field R does not own is ignored (crew.field_not_owned); an
//    unlabelled input (kNoRole) applies each field S holds the owning role of. Helm fields
//    while the autohelm is engaged: crew.autohelm_engaged. Range rules per field
//    (crew.clamped / crew.out_of_range).
//  - The autohelm is engaged when no station holds Helmsman or the OOD sets `autohelm`;
//    it then writes the helm fields every tick, steering to the ordered course, depth and
//    speed (the last orders; orders never given are taken from the current state).
// Run phase: no allocation, no blocking, no exceptions, no text formatting.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "kernel/component.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/crew/auth.hpp"
#include "kernel/crew/autohelm.hpp"
#include "kernel/crew/crew_config.hpp"
#include "kernel/crew/master_state.hpp"
#include "kernel/crew/roles.hpp"
#include "kernel/crew/wire.hpp"
#include "kernel/mailbox.hpp"
#include "kernel/ownship.hpp"
#include "kernel/rejections.hpp"
#include "kernel/spsc_ring.hpp"

namespace keel::kernel {
struct TickStats;  // kernel/tick_stats.hpp (not included: its Phase would clash in users)
}

namespace keel::kernel::crew {

using MasterRing = LatestRing<MasterState, 8>;

class Arbiter final : public Component {
 public:
  static constexpr size_t kMaxRequests = 128;  // claims/releases/assigns per tick
  static constexpr size_t kMaxControls = 128;  // control inputs per tick
  static constexpr size_t kMaxMasterReaders = 4;

  Arbiter(const CrewConfig& cfg, ControlState& controls, const OwnShip& own, Rejections& rejections);
  ~Arbiter() override;

  // Configure phase: keys into the authenticator, reasons registered. False and `error`.
  [[nodiscard]] bool configure(std::string& error);
  // Configure phase: the range of a number field for this vehicle (rpm to +-MAX_RPM, the
  // surfaces to their limits: issue 14), in place of the field's generic range. Orders
  // beyond it get the field's rule (clamped or refused) and are counted like any other.
  void set_range(Field f, double min, double max) noexcept {
    range_min_[static_cast<size_t>(f)] = min;
    range_max_[static_cast<size_t>(f)] = max;
  }
  [[nodiscard]] double range_max(Field f) const noexcept { return range_max_[static_cast<size_t>(f)]; }
  // Configure phase: a ring of master states for one reader thread (CAN, DDS emitters).
  MasterRing* add_master_reader();
  // Configure phase: the sensors' readout (kernel/sensors), copied into every master state.
  void set_sensor_readout(const sensors::SensorReadout* readout) noexcept { sensor_readout_ = readout; }
  // The weapons' readout (kernel/weapons), copied into every master state in emit.
  void set_weapons_readout(const weapons::WeaponsReadout* readout) noexcept { weapons_readout_ = readout; }

  [[nodiscard]] std::string_view name() const noexcept override { return "crew"; }
  void freeze() override;
  void on_input(const InputView& input, const TickContext& ctx) noexcept override;
  void arbitrate(const TickContext& ctx) noexcept override;
  void emit(const TickContext& ctx) noexcept override;
  void hash_state(StateHasher& h) const noexcept override;
  void status(StatusFigures& out) const noexcept override;

  // For other transports' decoders (CAN) in the kernel thread: the verifier, and the
  // hand-over of a decoded message with the result of verify_*. kOk queues the message
  // (it counts as a heartbeat of msg.station); any other result is counted under its
  // reason with `subject` (e.g. the CAN id) and `detail` (a string literal).
  Authenticator& authenticator() noexcept { return auth_; }
  void submit(const CrewMessage& msg, AuthResult auth, uint32_t subject, const TickContext& ctx,
              std::string_view detail = "crew input") noexcept;
  // Counts a decoder's refusal of a malformed crew message (crew.malformed).
  void refuse_malformed(uint32_t subject, const TickContext& ctx, std::string_view detail) noexcept;

  // Results (kernel thread, or after the run).
  [[nodiscard]] StationId holder(Role r) const noexcept { return holder_[static_cast<size_t>(r)]; }
  [[nodiscard]] bool autohelm_engaged() const noexcept { return autohelm_engaged_; }
  [[nodiscard]] bool bench_mode() const noexcept { return cfg_.bench_mode; }
  [[nodiscard]] const CrewConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] const Mailbox<MasterState>& master() const noexcept { return master_box_; }
  [[nodiscard]] const MasterState& last_master() const noexcept { return master_; }
  // Configure: I/O alarms to show in the master state (kAlarmLogWriteFailed); may be null.
  void watch_io_alarms(const IoAlarms* a) noexcept { io_alarms_ = a; }
  // Configure: the kernel's deadline statistics (read in emit, on the kernel thread): a tick
  // that overran its deadline raises kAlarmDeadlineMissed for alarm_hold_s of simulated
  // time. Wall-clock facts: shown in the master state, never hashed; may be null.
  void watch_deadline(const TickStats* s) noexcept { deadline_stats_ = s; }
  // Configure: the console bus whose bus-off raises kAlarmCanBusOff (read in emit); may be null.
  void watch_bus(const BusOffSource* b) noexcept { bus_ = b; }
  [[nodiscard]] uint64_t stations_lost() const noexcept { return stations_lost_; }
  [[nodiscard]] uint64_t handovers() const noexcept { return handovers_; }
  // Relief requests that expired before the holder released the role.
  [[nodiscard]] uint64_t reliefs_expired() const noexcept { return reliefs_expired_; }
  // The last relief of a role: who held it, who asked and when, when it was granted
  // (from == kNoStation: none yet).
  struct ReliefRecord {
    StationId from = kNoStation;
    StationId to = kNoStation;
    int64_t asked_ns = 0;
    int64_t granted_ns = 0;
  };
  [[nodiscard]] const ReliefRecord& last_relief(Role r) const noexcept { return last_relief_[static_cast<size_t>(r)]; }
  // Ticks on which no station held Helmsman (the autohelm steered).
  [[nodiscard]] uint64_t ticks_helm_free() const noexcept { return ticks_helm_free_; }
  [[nodiscard]] uint64_t ticks_autohelm() const noexcept { return ticks_autohelm_; }

 private:
  const IoAlarms* io_alarms_ = nullptr;
  const TickStats* deadline_stats_ = nullptr;
  const BusOffSource* bus_ = nullptr;
  uint64_t deadline_misses_seen_ = 0;   // overruns + skipped slots last seen (not hashed)
  int64_t deadline_missed_ns_ = -1;     // simulated time of the last new miss (not hashed)
  [[nodiscard]] RangeOutcome range(Field f, double v, double& out) const noexcept {
    const auto i = static_cast<size_t>(f);
    return apply_range(f, v, out, range_min_[i], range_max_[i]);
  }
  std::array<double, kFieldCount> range_min_ = [] {
    std::array<double, kFieldCount> a{};
    for (size_t i = 0; i < kFieldCount; ++i) a[i] = kFields[i].min;
    return a;
  }();
  std::array<double, kFieldCount> range_max_ = [] {
    std::array<double, kFieldCount> a{};
    for (size_t i = 0; i < kFieldCount; ++i) a[i] = kFields[i].max;
    return a;
  }();
  struct Station {
    StationId id = kNoStation;
    int64_t last_seen_ns = 0;
    bool seen = false;
    bool alive = false;
    bool lost = false;
    bool silenced = false;
    uint8_t last_claim_role = kNoRole;
    bool last_claim_granted = false;
    StationId last_claim_holder = kNoStation;
  };
  struct Request {
    MessageType type = MessageType::kClaim;
    StationId station = 0;
    uint64_t seq = 0;      // the message counter (or arrival index for station 0)
    uint32_t arrival = 0;  // position in this tick
    RoleSet roles;
    StationId target = kNoStation;
  };
  struct Relief {
    StationId claimant = kNoStation;
    int64_t asked_ns = 0;
    int64_t expires_ns = 0;
  };

  void accept(const CrewMessage& msg, const TickContext& ctx) noexcept;
  void refuse(ReasonId reason, uint32_t subject, const TickContext& ctx, std::string_view detail) noexcept;
  Station* station(StationId id) noexcept;
  bool admit_bench(StationId id) noexcept;  // bench mode: a keyless station takes a free slot
  [[nodiscard]] const Station* station(StationId id) const noexcept;
  [[nodiscard]] bool holds(StationId s, Role r) const noexcept { return holder_[static_cast<size_t>(r)] == s; }
  void set_holder(Role r, StationId s) noexcept;
  void check_timeouts(const TickContext& ctx) noexcept;
  void resolve_requests(const TickContext& ctx) noexcept;
  void claim(const Request& q, Role r, const TickContext& ctx) noexcept;
  void release(const Request& q, Role r, const TickContext& ctx) noexcept;
  void assign(const Request& q, Role r, const TickContext& ctx) noexcept;
  void apply_control(const CrewMessage& m, const TickContext& ctx) noexcept;
  void run_autohelm(const TickContext& ctx) noexcept;
  void set_field(Field f, double v) noexcept;
  [[nodiscard]] std::string_view held_detail(Role r, StationId holder) const noexcept;

  CrewConfig cfg_;
  ControlState& ctl_;
  const OwnShip& own_;
  Rejections& rej_;
  Authenticator auth_;
  Autohelm autohelm_;

  // Reasons.
  std::array<ReasonId, kAuthResultCount> auth_reason_{};
  ReasonId r_malformed_ = 0, r_unauthenticated_ = 0, r_not_holder_ = 0, r_field_not_owned_ = 0,
           r_out_of_range_ = 0, r_clamped_ = 0, r_role_held_ = 0, r_autohelm_ = 0, r_queue_full_ = 0,
           r_silenced_ = 0, r_not_ood_ = 0, r_not_alive_ = 0;

  // Stations: slot 0 is the scenario station; index_ maps ids to slots.
  std::array<Station, kMaxStations + 1> stations_{};
  size_t station_count_ = 0;
  std::array<uint8_t, 256> index_{};

  std::array<StationId, kRoleCount> holder_{};
  std::array<Relief, kRoleCount> relief_{};
  std::array<ReliefRecord, kRoleCount> last_relief_{};
  std::array<Request, kMaxRequests> requests_{};
  size_t request_count_ = 0;
  std::array<CrewMessage, kMaxControls> controls_{};
  size_t control_count_ = 0;
  uint32_t arrival_ = 0;

  bool autohelm_engaged_ = false;
  uint64_t orders_given_ = 0;  // Field bits of ordered fields some station has set
  uint64_t generation_ = 0;
  uint64_t refused_total_ = 0;
  int64_t last_refusal_ns_ = -1;
  StationId lost_station_ = kNoStation;
  uint64_t stations_lost_ = 0;
  uint64_t handovers_ = 0;
  uint64_t reliefs_expired_ = 0;
  uint64_t ticks_helm_free_ = 0;
  uint64_t ticks_autohelm_ = 0;
  int64_t now_ns_ = 0;

  // "helmsman held by station 2" details, per (role, holder slot), built at configure.
  std::vector<std::array<char, 48>> held_text_;
  size_t held_slots_ = 0;

  MasterState master_{};
  const sensors::SensorReadout* sensor_readout_ = nullptr;
  const weapons::WeaponsReadout* weapons_readout_ = nullptr;
  Mailbox<MasterState> master_box_;
  std::array<std::unique_ptr<MasterRing>, kMaxMasterReaders> rings_{};
  size_t ring_count_ = 0;
};

// Nearest engine-order-telegraph bell for a speed (by the bell table).
[[nodiscard]] double eot_for_speed(const std::array<double, 9>& bells_kn, double speed_kn) noexcept;

}  // namespace keel::kernel::crew
