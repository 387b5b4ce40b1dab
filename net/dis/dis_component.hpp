// The DIS component: Keel's part of a DIS exercise, run in the kernel thread.
//
// Rate: every tick. Budget: decoding is O(PDUs this tick, <= max_pdus_per_tick); the step
// dead-reckons every remote entity (10,000 in well under 1 ms here, see make bench).
// Inputs:
//  - kDisPdu inputs (one UDP datagram each, possibly several bundled PDUs): decoded in
//    on_input. Entity State of the configured exercise from other entities fills the remote
//    entity table (own echoes and other exercises are ignored and counted); Stop/Freeze and
//    Start/Resume addressed to this simulation (or to all) from the configured simulation
//    manager (else refused: dis.siman_refused) freeze/resume the kernel through
//    KernelControl::request_freeze and are acknowledged (Acknowledge PDU, able to comply);
//    Fire and Detonation from others are decoded and counted (for the weapons issue); Set
//    Data, Data and Comment are decoded (records checked) and counted; any other type is
//    skipped and counted by type. Malformed PDUs are refused by reason (dis.truncated,
//    dis.length_mismatch, dis.count_overrun, dis.unknown_version, dis.non_finite, and
//    dis.out_of_bounds for values outside physical bounds, naming the field) and
//    change nothing else; a new entity with the table full is refused (dis.table_full).
//  - kernel::OwnShip (read in emit): the own ship's true state, written by the vehicle.
// Outputs (emit): the own ship's Entity State when OwnEntity says so (thresholds, heartbeat,
// appearance), Acknowledge PDUs, and Fire/Detonation PDUs requested by the weapons through
// send_fire()/send_detonation(), all handed to a DatagramSink (the UDP transport; none in
// batch and replay, where the decisions still run and are hashed).
// Run phase: no allocation, no blocking, no text formatting.
#pragma once

#include <array>
#include <cstdint>

#include "kernel/component.hpp"
#include "kernel/ownship.hpp"
#include "kernel/rejections.hpp"
#include "net/dis/config.hpp"
#include "net/dis/entity_table.hpp"
#include "net/dis/own_entity.hpp"
#include "net/dis/pdu.hpp"
#include "net/dis/udp_transport.hpp"

namespace keel::net::dis {

// Deterministic counters (a function of the inputs; part of the state hash).
struct DisStats {
  uint64_t datagrams = 0;
  uint64_t pdus = 0;
  std::array<uint64_t, 256> received_by_type{};  // well-formed PDUs, by PDU type
  std::array<uint64_t, 256> skipped_by_type{};   // unsupported types, by PDU type
  uint64_t refused = 0;
  uint64_t other_exercise = 0;
  uint64_t own_echoes = 0;
  uint64_t entity_updates = 0;
  uint64_t out_of_order = 0;
  uint64_t siman_not_addressed = 0;
  uint64_t siman_refused = 0;  // addressed to us, but not from [dis] simulation_manager
  uint64_t freezes = 0, resumes = 0, acks_sent = 0;
  uint64_t fire_received = 0, detonation_received = 0;
  uint64_t datum_pdus = 0, datum_bytes = 0;
  uint64_t es_sent = 0, fire_sent = 0, detonation_sent = 0;
  uint64_t weapon_es_sent = 0;  // Entity State PDUs of weapons in flight
  uint64_t tx_refused = 0;  // the sink could not queue (ring full): I/O, not hashed
};

// A weapon launch for send_fire(): world positions and velocities in ECEF.
struct FireRequest {
  EntityId target{};    // 0:0:0 = unknown
  EntityId munition{};  // the weapon's entity id if it is simulated as an entity, else 0:0:0
  MunitionDescriptor descriptor{};
  Vec3d location_ecef_m{};
  Vec3f velocity_ecef_mps{};
  float range_m = 0;
  uint32_t fire_mission = 0;
};
struct DetonationRequest {
  EventId event{};  // from send_fire()
  EntityId target{};
  EntityId munition{};
  MunitionDescriptor descriptor{};
  Vec3d location_ecef_m{};
  Vec3f velocity_ecef_mps{};
  Vec3f location_entity_m{};  // relative to the target's body
  DetonationResult result = DetonationResult::kDetonation;
};

class DisComponent final : public kernel::Component {
 public:
  // `sink` may be null (batch, replay). `origin` is the run's NED origin (for pos_ned_m).
  DisComponent(const DisConfig& cfg, const kernel::OwnShip& own, const dynamics::NedOrigin& origin,
               kernel::Rejections& rejections, DatagramSink* sink);

  [[nodiscard]] std::string_view name() const noexcept override { return "dis"; }
  void on_input(const kernel::InputView& input, const kernel::TickContext& ctx) noexcept override;
  void step(const kernel::TickContext& ctx) noexcept override;
  void emit(const kernel::TickContext& ctx) noexcept override;
  void hash_state(kernel::StateHasher& h) const noexcept override;
  void status(kernel::StatusFigures& out) const noexcept override;

  // Weapons (kernel thread): queue a Fire PDU now; returns its event id (for the Detonation).
  EventId send_fire(const FireRequest& f, const kernel::TickContext& ctx) noexcept;
  void send_detonation(const DetonationRequest& d, const kernel::TickContext& ctx) noexcept;
  // Weapons: an Entity State of a weapon in flight (header filled here). t_ns: its sample time.
  void send_entity_state(EntityState& es, int64_t t_ns) noexcept;
  void send_fire_at(const FireRequest& f, int64_t t_ns, EventId& event) noexcept;
  void send_detonation_at(const DetonationRequest& d, int64_t t_ns) noexcept;
  // The own ship's damage appearance (0..3).
  void set_own_damage(uint8_t level) noexcept { own_entity_.set_damage(level); }
  // Detonations from other simulations decoded this tick (cleared at the end of emit).
  struct RemoteDetonation {
    EntityId firing;
    Vec3d location_ecef_m;
    uint8_t result = 0;
  };
  static constexpr size_t kMaxRemoteDetonations = 32;
  [[nodiscard]] size_t remote_detonation_count() const noexcept { return remote_det_count_; }
  [[nodiscard]] const RemoteDetonation& remote_detonation(size_t i) const noexcept { return remote_dets_[i]; }

  // The contact list (periscope, weapons): read-only.
  [[nodiscard]] const EntityTable& remote_entities() const noexcept { return table_; }
  [[nodiscard]] const DisStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const OwnEntity& own_entity() const noexcept { return own_entity_; }
  [[nodiscard]] const DisConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] int64_t last_step_ns() const noexcept { return t_now_ns_; }

 private:
  void handle_pdu(Error e, const AnyPdu& p, const kernel::TickContext& ctx) noexcept;
  void handle_entity_state(const EntityState& es, const kernel::TickContext& ctx) noexcept;
  void handle_siman(const AnyPdu& p, const kernel::TickContext& ctx) noexcept;
  [[nodiscard]] bool addressed_to_us(const EntityId& receiving) const noexcept;
  void transmit(std::span<const uint8_t> bytes) noexcept;
  [[nodiscard]] Header header_now(int64_t t_ns) const noexcept;

  DisConfig cfg_;
  const kernel::OwnShip& own_;
  kernel::Rejections& rej_;
  DatagramSink* sink_;
  EntityTable table_;
  OwnEntity own_entity_;
  DisStats stats_;
  AnyPdu scratch_;
  EntityState es_out_;
  std::array<uint8_t, kMaxPduBytes> tx_buf_{};
  std::array<kernel::ReasonId, kErrorCount> reason_ids_{};
  kernel::ReasonId table_full_id_ = 0;
  kernel::ReasonId out_of_bounds_id_ = 0;
  kernel::ReasonId siman_refused_id_ = 0;
  uint8_t frozen_behavior_ = 0;  // of the Stop/Freeze in force
  bool resume_pending_ = false;  // Start/Resume taken; the kernel resumes at the next tick
  uint16_t next_event_ = 1;
  int64_t t_now_ns_ = 0;
  std::array<RemoteDetonation, kMaxRemoteDetonations> remote_dets_{};
  size_t remote_det_count_ = 0;
};

}  // namespace keel::net::dis
