// The CAN side of crew control, as two kernel::Components the topology places around the
// crew arbiter:  CanConsoles ("can", before crew) -> crew::Arbiter -> CanMasterOut
// ("can_out", after crew), so frames decoded in a tick are applied in that tick and the
// master state sent in a tick is that tick's.
//
// CanConsoles. Rate: every tick. Budget: per received frame one catalogue lookup, a few
// bit-field extractions and one AES-CMAC (crew's verify_classic).
// Inputs: kCanFrame (hal/can/can_frame.hpp wire layout), decoded in the kernel thread:
//  - console frames (ids 0x100..0x3FF, panels_can/keel_consoles.dbc): the station is the
//    low 4 bits of the id; freshness and MAC are verified by the crew authenticator
//    (SecOC classic: 8-bit freshness, 24-bit MAC, freshness_window; the heartbeat's
//    32-bit freshness resynchronises). A control frame becomes a crew control input
//    labelled with the message's role, a RoleRequest a claim/release/assign, a Heartbeat
//    a heartbeat (the arbiter times stations out on heartbeat_timeout_s and hands a lost
//    helm to the autohelm). Claims and heartbeats go to the arbiter at once; control
//    inputs are staged and handed over in this component's arbitrate phase (before the
//    arbiter's), one per (station, message) per tick: a later frame of the same message
//    from the same station in the same tick replaces the staged one (cyclic frames carry
//    absolute settings, so the tick's outcome is the same; counted as coalesced) unless
//    a momentary control differs, then the staged one is handed over first so no edge is
//    lost. A saturated bus (8,000 frames/s = 160 a tick at 50 Hz) thus stays within the
//    arbiter's per-tick queue.
//  - refused, counted by reason with the CAN id as subject, never applied:
//      can.unknown_id   id in the console range that the catalogue does not define
//                       (or an extended/remote frame there)
//      can.bad_length   length (or classic/FD format) differs from the DBC
//      can.bad_station  station 0 in the id (station 0 is the internal scenario station)
//      can.out_of_range a signal outside its DBC [min|max] (detail: the signal name)
//      can.malformed    the kCanFrame input itself is not a valid frame
//      crew.bad_mac, crew.replay, crew.unknown_station, ...: the authenticator's verdict
//    Frames outside the console range (other traffic on a shared bus, master-state
//    echoes) are ignored without counting.
//  - error frames: the bus state (active/warning/passive/bus-off), shown in MsCrew.
//    An error frame flagged kCanBridged came from a remote bridge (a cannelloni peer): it
//    reports the peer's bus, unauthenticated, so it is advisory: counted (remote error
//    frames, remote bus-off reports) and shown as MsCrew remote_bus_state with its reason
//    (the error class), never as Keel's bus_state nor its bus-off alarm (issue 15, item 11).
// State hash: bus state, remote bus state, error-frame, accepted and coalesced counts (all
// follow from inputs).
//
// CanMasterOut. Outputs (emit phase): the master-state frames 0x500..0x507 to the CanTx
// every master_period_ms and when the master state's control_generation or the bus state
// changes (at most once per min_gap_ms), exactly as the DBC lays them out. Values beyond a signal's range
// are saturated to it (a display value, never a refusal). No simulation state.
// Run phase (both): no allocation, blocking, exceptions or text formatting.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hal/can/can_bus.hpp"
#include "hal/can/can_frame.hpp"
#include "kernel/component.hpp"
#include "kernel/crew/arbiter.hpp"
#include "kernel/ownship.hpp"
#include "kernel/rejections.hpp"
#include "panels_can/catalogue.hpp"
#include "panels_can/consoles_config.hpp"

namespace keel::panels_can {

// Per-station CAN statistics (the summary's can.stations; I/O-free, deterministic).
struct ConsoleStationStats {
  uint64_t frames = 0;    // authenticated and passed to crew
  uint64_t refused = 0;   // refused by a can.* or crew.* reason
  uint64_t heartbeats = 0;
  int64_t last_heartbeat_ns = -1;  // simulated time
  uint8_t console_kind = 0;        // from its heartbeat
};

// Why a remote bridge's bus state is what it is: the error class of its last error frame
// (MsCrew remote_bus_reason).
enum class RemoteBusReason : uint8_t {
  kNone = 0, kBusOff = 1, kController = 2, kRestarted = 3, kNoAck = 4, kBusError = 5, kOther = 6
};
const char* remote_bus_reason_name(RemoteBusReason r) noexcept;

class CanConsoles final : public kernel::Component, public kernel::crew::BusOffSource {
 public:
  CanConsoles(const ConsolesConfig& cfg, kernel::crew::Arbiter& arbiter, kernel::Rejections& rejections);

  [[nodiscard]] std::string_view name() const noexcept override { return "can"; }
  void on_input(const kernel::InputView& input, const kernel::TickContext& ctx) noexcept override;
  void arbitrate(const kernel::TickContext& ctx) noexcept override;
  void hash_state(kernel::StateHasher& h) const noexcept override;
  void status(kernel::StatusFigures& out) const noexcept override;

  [[nodiscard]] hal::BusState bus_state() const noexcept { return bus_state_; }
  // What the consoles are shown: the bus state, but bus-off held for kBusOffHold_ns after
  // the last bus-off (on a bus with live consoles the state returns to active within a
  // frame time; operators must still see it happened).
  [[nodiscard]] hal::BusState shown_bus_state(int64_t now_ns) const noexcept {
    return last_bus_off_ns_ >= 0 && now_ns - last_bus_off_ns_ < kBusOffHold_ns ? hal::BusState::kBusOff : bus_state_;
  }
  static constexpr int64_t kBusOffHold_ns = 2'000'000'000;
  [[nodiscard]] bool bus_off_shown(int64_t now_ns) const noexcept override {
    return shown_bus_state(now_ns) == hal::BusState::kBusOff;
  }
  // The remote bridge's reported bus state (advisory), held in bus-off the same way.
  [[nodiscard]] hal::BusState remote_bus_state() const noexcept { return remote_bus_state_; }
  [[nodiscard]] hal::BusState shown_remote_bus_state(int64_t now_ns) const noexcept {
    return last_remote_bus_off_ns_ >= 0 && now_ns - last_remote_bus_off_ns_ < kBusOffHold_ns ? hal::BusState::kBusOff
                                                                                            : remote_bus_state_;
  }
  [[nodiscard]] RemoteBusReason remote_bus_reason() const noexcept { return remote_reason_; }
  [[nodiscard]] uint64_t remote_error_frames() const noexcept { return remote_error_frames_; }
  [[nodiscard]] uint64_t remote_bus_off_reports() const noexcept { return remote_bus_off_reports_; }
  [[nodiscard]] uint64_t frames_in() const noexcept { return frames_in_; }
  [[nodiscard]] uint64_t frames_accepted() const noexcept { return frames_accepted_; }
  [[nodiscard]] uint64_t frames_coalesced() const noexcept { return frames_coalesced_; }
  [[nodiscard]] uint64_t error_frames() const noexcept { return error_frames_; }
  [[nodiscard]] uint64_t bus_off_events() const noexcept { return bus_off_events_; }
  [[nodiscard]] const ConsoleStationStats& station(uint8_t id) const noexcept { return stations_[id & 0x0F]; }


 private:
  static constexpr size_t kStagedMessages = 16;  // console messages per station (catalogue: 10)
  struct Staged {
    bool used = false;
    uint32_t can_id = 0;
    std::string_view name;
    kernel::crew::CrewMessage msg;
  };
  void refuse(kernel::ReasonId r, uint32_t id, const kernel::TickContext& ctx, std::string_view detail) noexcept;
  void on_error_frame(const hal::CanFrame& f, int64_t now_ns) noexcept;
  void stage(const kernel::crew::CrewMessage& msg, size_t message_index, uint32_t can_id, std::string_view name,
             const kernel::TickContext& ctx) noexcept;

  ConsolesConfig cfg_;
  kernel::crew::Arbiter& arbiter_;
  kernel::Rejections& rej_;
  kernel::ReasonId r_unknown_id_, r_bad_length_, r_bad_station_, r_out_of_range_, r_malformed_;

  hal::BusState bus_state_ = hal::BusState::kActive;
  uint64_t frames_in_ = 0;
  uint64_t frames_accepted_ = 0;
  uint64_t error_frames_ = 0;
  uint64_t bus_off_events_ = 0;
  uint64_t frames_coalesced_ = 0;
  int64_t last_bus_off_ns_ = -1;
  hal::BusState remote_bus_state_ = hal::BusState::kActive;
  RemoteBusReason remote_reason_ = RemoteBusReason::kNone;
  uint64_t remote_error_frames_ = 0;
  uint64_t remote_bus_off_reports_ = 0;
  int64_t last_remote_bus_off_ns_ = -1;
  std::array<ConsoleStationStats, 16> stations_{};
  // This tick's staged control inputs, by (station, message); order = first arrival.
  std::array<Staged, 16 * kStagedMessages> staged_{};
  std::array<uint16_t, 16 * kStagedMessages> staged_order_{};
  size_t staged_count_ = 0;
};

class CanMasterOut final : public kernel::Component {
 public:
  CanMasterOut(const ConsolesConfig& cfg, const kernel::crew::Arbiter& arbiter, const CanConsoles& in,
               const kernel::OwnShip& own, hal::CanTx* tx) noexcept
      : cfg_(cfg), arbiter_(arbiter), in_(in), own_(own), tx_(tx) {}
  [[nodiscard]] std::string_view name() const noexcept override { return "can_out"; }
  void emit(const kernel::TickContext& ctx) noexcept override;
  void status(kernel::StatusFigures& out) const noexcept override;

  // Encodes every master-state frame for `ms` into `out` (tools, tests). Returns the count.
  size_t encode_master(const kernel::crew::MasterState& ms, std::span<hal::CanFrame> out) const noexcept;
  [[nodiscard]] uint64_t frames_out() const noexcept { return frames_out_; }
  [[nodiscard]] uint64_t tx_refused() const noexcept { return tx_refused_; }

 private:
  ConsolesConfig cfg_;
  const kernel::crew::Arbiter& arbiter_;
  const CanConsoles& in_;
  const kernel::OwnShip& own_;
  hal::CanTx* tx_;
  // Output schedule (not simulation state: not hashed).
  int64_t last_master_ns_ = -1;
  int64_t last_change_ns_ = -1;
  uint64_t last_generation_ = ~uint64_t{0};
  hal::BusState last_bus_state_ = hal::BusState::kActive;
  hal::BusState last_remote_bus_state_ = hal::BusState::kActive;
  uint64_t frames_out_ = 0;
  uint64_t tx_refused_ = 0;
};

}  // namespace keel::panels_can
