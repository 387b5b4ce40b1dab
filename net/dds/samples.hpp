// Internal to net/dds: Keel state -> DDS samples (kernel thread, no allocation), and the
// ControlInput sample <-> wire field copy. Used by the bridge, its tests and benchmarks.
#pragma once

#include <cstdint>
#include <span>

#include "kernel/crew/master_state.hpp"
#include "kernel/kernel.hpp"
#include "kernel/ownship.hpp"
#include "kernel/sensors/sonar.hpp"
#include "net/dis/entity_table.hpp"
#include "net/dds/cdds.hpp"
#include "net/dds/control_wire.hpp"

namespace keel::net::dds {

void fill_vehicle_state(const kernel::OwnShip& s, uint64_t tick, VehicleStateMsg& out) noexcept;
// Every member of the crew master state (I/O thread).
void fill_master_state(const kernel::crew::MasterState& s, MasterStateMsg& out) noexcept;
void fill_sensor_readout(const kernel::sensors::SensorReadout& s, keel_msgs_msg_dds__SensorReadout_& out) noexcept;

// Kernel thread -> dds-pub: a plain copy of one remote entity table entry (the table's
// Eigen members are not trivially copyable), or the marker that ends a round-robin pass.
// The orientation travels as the terms it is dead-reckoned from (dds-pub reckons it with
// net::dis::dead_reckon_orientation, bit for bit EntityTable::r_ecef_from_body): the
// kernel thread only copies.
struct RemoteRecord {
  bool end_of_pass = false;
  uint64_t pass = 0;
  int64_t t_sample_ns = 0;
  uint16_t site = 0, application = 0, entity = 0;
  int64_t t_update_ns = 0;
  uint64_t updates = 0;
  uint8_t exercise = 0, force_id = 0, kind = 0, domain = 0;
  uint16_t country = 0;
  uint8_t category = 0, subcategory = 0, specific = 0, extra = 0;
  uint8_t marking_charset = 0, dr_algorithm = 0;
  std::array<uint8_t, 11> marking{};
  uint32_t appearance = 0, capabilities = 0;
  std::array<double, 3> pos_ecef_m{}, pos_ned_m{}, v0{}, a0{}, w{};
  std::array<double, 9> r0{}, r0_w{}, r0_w2{};  // column-major (Eigen's storage order)
  double w_norm = 0, dr_elapsed_s = 0;
};
// Kernel thread: copies (no conversions, no dead reckoning).
void copy_remote(const net::dis::EntityTable& table, size_t i, int64_t t_sample_ns, RemoteRecord& out) noexcept;
// dds-pub: the sample, with the orientation dead-reckoned and geodetic position and Euler
// angles (ECEF and NED) derived.
void fill_remote_entity(const RemoteRecord& r, RemoteEntityMsg& out) noexcept;

// dds-pub: one sonar waterfall row (kernel/sensors/sonar.hpp) for the own ship `id`.
void fill_sonar_waterfall(const kernel::sensors::WaterfallRow& r, const net::dis::EntityId& id,
                          SonarWaterfallMsg& out) noexcept;

// The DDS bridge's own counters, folded into the health sample.
struct IoCounters {
  uint64_t written = 0, ring_dropped = 0, write_errors = 0, control_received = 0,
           control_dropped = 0;
  bool log_write_failed = false;
  uint64_t log_dropped_records = 0;
};
void fill_health(const kernel::Kernel& k, const kernel::TickContext& ctx, const IoCounters& io,
                 KernelHealthMsg& out) noexcept;

void to_fields(const ControlInputMsg& in, ControlInputFields& out) noexcept;  // clamps sizes
void to_msg(const ControlInputFields& in, ControlInputMsg& out) noexcept;
// The kControlInput bytes for a received sample (kMalformedWire when out of bounds).
[[nodiscard]] size_t wire_of(const ControlInputMsg& in, std::span<uint8_t> out) noexcept;

}  // namespace keel::net::dds
