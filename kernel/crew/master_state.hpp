// The master state (thesis IV.C "master communication packet"): the current setting of
// every control position on all three panels, ordered and actual course/depth/speed, role
// holders and alarms. Produced by the arbiter in the emit phase of every tick, fixed size,
// trivially copyable; published through a kernel::Mailbox (latest value) and LatestRings
// (one per reader: the CAN and DDS emitters), which send it to every station at >= 10 Hz
// and whenever `control_generation` changes, so a late-joining panel is complete within
// one period.
#pragma once

#include <array>
#include <cstdint>

#include "kernel/control_fields.hpp"
#include "kernel/io_alarms.hpp"
#include "kernel/crew/auth.hpp"
#include "kernel/crew/roles.hpp"
#include "kernel/sensors/readout.hpp"
#include "kernel/weapons/readout.hpp"

namespace keel::kernel::crew {

// Alarm bits.
enum Alarm : uint32_t {
  kAlarmConsoleLost = 1u << 0,       // a station holding a role stopped sending (timed out)
  kAlarmInputsRefused = 1u << 1,     // a crew input was refused in the last alarm_hold_s
  kAlarmAutohelmEngaged = 1u << 2,   // the autohelm owns the helm fields
  kAlarmBenchMode = 1u << 3,         // authentication is off (bench mode)
  kAlarmNoKeys = 1u << 4,            // no key file: only the scenario station can act
  kAlarmLogWriteFailed = 1u << 5,    // the input log cannot be written (an I/O alarm, not hashed)
  kAlarmOwnShipHit = 1u << 6,        // a Detonation within lethal range of the own ship (kernel/weapons)
  kAlarmDisSendFailed = 1u << 7,     // DIS datagrams cannot be sent (an I/O alarm, not hashed)
  kAlarmDeadlineMissed = 1u << 8,    // a tick overran its deadline in the last alarm_hold_s (wall clock, not hashed)
  kAlarmCanBusOff = 1u << 9,         // the console CAN bus went off (held as the consoles show it; panels_can)
};

// A bus whose bus-off the master state shows (panels_can's CanConsoles): so a DDS panel or an
// instructor sees it too, not only consoles on the bus that is off.
class BusOffSource {
 public:
  virtual ~BusOffSource() = default;
  [[nodiscard]] virtual bool bus_off_shown(int64_t now_ns) const noexcept = 0;
};

struct StationStatus {
  StationId id = kNoStation;
  uint8_t roles = 0;            // RoleSet bits held
  uint8_t alive = 0;            // 1 while heartbeats arrive in time
  uint8_t lost = 0;             // 1 from a timeout until the station is heard again
  uint8_t last_claim_role = kNoRole;      // the last claim this station made...
  uint8_t last_claim_granted = 0;         // ...whether it was granted...
  StationId last_claim_holder = kNoStation;  // ...and, if refused, who holds the role
  uint8_t reserved = 0;
  uint64_t last_counter = 0;    // last accepted freshness counter
};

struct MasterState {
  uint64_t tick = 0;
  int64_t t_sample_ns = 0;        // simulated time of this sample
  uint64_t control_generation = 0;  // increments whenever any control position or holder changes
  std::array<double, kFieldCount> controls{};  // every control position, kernel::Field order
  // Ordered (from controls) and actual (from kernel::OwnShip) course, depth, speed.
  double ordered_course_deg = 0, ordered_depth_m = 0, ordered_speed_kn = 0;
  double course_deg = 0, depth_m = 0, speed_kn = 0;
  std::array<StationId, kMaxRoles> holder{};  // per role id: station, kNoStation, kAutohelmHolder
  uint32_t alarms = 0;                        // Alarm bits
  StationId lost_station = kNoStation;        // the most recently lost station
  uint8_t station_count = 0;
  uint16_t reserved = 0;
  uint64_t refused_total = 0;                 // crew refusals since start (all reasons)
  std::array<StationStatus, kMaxStations + 1> stations{};  // [0] = scenario station
  sensors::SensorReadout sensors{};  // periscope, last mark, trackers, solution (kernel/sensors)
  weapons::WeaponsReadout weapons{};  // tubes, load, fire control, last refusal (kernel/weapons)
};

}  // namespace keel::kernel::crew
