// The console emulator's protocol side (used by tools/keel-console): what a physical
// helm / throttle / joystick / OOD / weapons console does on the bus, without the screen.
//
//  - Sends, for each role it is set up for, that role's messages from keel_consoles.dbc:
//    cyclically (GenMsgCycleTime) and at once on change, but only while the master state
//    says the station holds the role (a console that does not hold the helm stays quiet
//    instead of drawing crew.not_holder refusals); every frame authenticated with the
//    station's key (SecOC classic, crew::Signer) or unsigned without a key.
//  - Sends a Heartbeat every 100 ms, and RoleRequest frames on claim()/release().
//  - Reads the master-state frames into a MasterView. While the station does not hold a
//    role, the console's own settings for that role follow the master state, so taking
//    the role never makes a control jump.
//  - Momentary controls (periscope mark, torpedo fire, launches) go to 1 for press_ms,
//    then back to 0 (the arbiter acts on the rising edge).
//  - Joystick mode: the helm role is driven through JoystickAxes (x -> rudder, y -> stern
//    planes, throttle -> rpm) instead of HelmSurfaces/HelmThrottle.
// Time is a parameter (now_ms); nothing here reads a clock, blocks, or allocates after
// construction.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "hal/can/can_frame.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/crew/auth.hpp"
#include "panels_can/catalogue.hpp"

namespace keel::panels_can {

inline constexpr uint8_t kRoleHelm = 0;  // crew role ids (kernel/crew/roles.hpp)
inline constexpr uint8_t kRoleOod = 1;
inline constexpr uint8_t kRoleWeapons = 2;
inline constexpr uint8_t kHolderAutohelm = 0xFE;
inline constexpr uint8_t kHolderNone = 0xFF;

// The master state as the consoles receive it (physical values from the MsXxx frames).
struct MasterView {
  std::array<double, kernel::kFieldCount> controls{};
  double course_deg = 0, depth_m = 0, speed_kn = 0, ordered_course_deg = 0;
  double actual_rudder_deg = 0, actual_stern_planes_deg = 0, actual_fairwater_planes_deg = 0;
  double actual_rpm = 0, pitch_deg = 0;
  double true_bearing_deg = 0, mark_range_m = 0;
  bool mark_range_valid = false;
  uint8_t mast = 0;  // 0 lowered, 1 raising, 2 raised, 3 lowering
  // MsMark: the last mark, periscope alarms and refusals.
  double mark_bearing_deg = 0, mark_bearing_sigma_deg = 0, mark_range_sigma_m = 0;
  uint8_t mark_tracker = 0, mark_source = 0, last_refusal = 0, in_view = 0;
  bool alarm_mast_too_fast = false, alarm_head_under = false;
  uint32_t marks = 0;
  // MsSolution: the target motion analysis solution.
  uint8_t solution_tracker = 0;
  bool solution_valid = false, solution_converged = false;
  double solution_range_m = 0, solution_range_sigma_m = 0, solution_course_deg = 0, solution_speed_kn = 0,
         solution_course_sigma_deg = 0;
  // MsTracker: one row per tracker number (index = number - 1).
  struct TrackerRow {
    bool seen = false, held = false, from_periscope = false, from_sonar = false;
    double bearing_deg = 0, signal_excess_db = 0, age_s = 0;
    uint32_t observations = 0;
  };
  std::array<TrackerRow, 16> trackers{};
  // MsTubes, MsTdc, MsFireControl: the torpedo room and the TDC (kernel/weapons).
  std::array<uint8_t, 4> tube_state{}, tube_weapon{};
  uint8_t stowed_torpedo = 0, stowed_harpoon = 0, stowed_tomahawk = 0, weapons_refusal = 0, in_flight = 0;
  uint8_t own_damage = 0, solution_source = 0;
  bool alarm_own_ship_hit = false, alarm_wire_cut = false, solution_entered = false;
  bool fc_valid = false, fc_in_range = false;
  double gyro_deg = 0, lead_deg = 0, run_time_s = 0, fc_range_m = 0, aob_deg = 0;
  std::array<uint8_t, 3> holder{kHolderNone, kHolderNone, kHolderNone};
  bool alarm_console_lost = false, alarm_inputs_refused = false, alarm_autohelm = false;
  bool alarm_bench_mode = false, alarm_no_keys = false;
  bool alarm_log_write_failed = false, alarm_dis_send_failed = false, alarm_deadline_missed = false;
  uint8_t bus_state = 0;
  uint8_t remote_bus_state = 0, remote_bus_reason = 0;  // advisory: a bridge's report
  uint8_t lost_station = kHolderNone;
  uint32_t refused_total = 0;
  struct Station {
    bool seen = false;
    uint8_t roles = 0;
    bool alive = false, lost = false, last_claim_granted = false;
    uint8_t last_claim_role = 0xFF, last_claim_holder = 0xFF;
  };
  std::array<Station, 16> stations{};
  uint64_t frames = 0;        // master-state frames received
  int64_t last_rx_ms = -1;
  uint16_t have = 0;          // bit per MsXxx message received at least once
};

struct ConsoleOptions {
  uint8_t station = 1;             // 1..15
  uint8_t roles = 0x07;            // bit per role: the panels this console has
  bool joystick = false;
  uint8_t console_kind = 6;        // Heartbeat.console_kind (6 = emulator)
  uint32_t heartbeat_ms = 100;
  uint32_t press_ms = 300;
};

class ConsoleEmulator {
 public:
  static constexpr size_t kMaxOut = 16;
  // `signer` (configured with the station's key) may be null: frames go out unsigned.
  ConsoleEmulator(const ConsoleOptions& opt, kernel::crew::Signer* signer) noexcept;

  void on_frame(const hal::CanFrame& f, int64_t now_ms) noexcept;
  // The frames due at now_ms into `out` (at most kMaxOut). Returns how many.
  size_t poll(int64_t now_ms, std::span<hal::CanFrame> out) noexcept;

  void claim(uint8_t role) noexcept { queue_request(role, 1); }
  void release(uint8_t role) noexcept { queue_request(role, 0); }
  // The station holds `role` according to the latest master state.
  [[nodiscard]] bool holds(uint8_t role) const noexcept;
  [[nodiscard]] uint8_t station() const noexcept { return opt_.station; }
  [[nodiscard]] const ConsoleOptions& options() const noexcept { return opt_; }

  // The console's settings (DBC-range clamped). set() marks the owning message changed.
  [[nodiscard]] double value(kernel::Field f) const noexcept { return value_[static_cast<size_t>(f)]; }
  void set(kernel::Field f, double v) noexcept;
  void nudge(kernel::Field f, double delta) noexcept { set(f, value(f) + delta); }
  void toggle(kernel::Field f) noexcept { set(f, value(f) != 0 ? 0 : 1); }
  void press(kernel::Field f, int64_t now_ms) noexcept;  // momentary: 1 for press_ms
  // Joystick axes, each -1..1 (throttle -1 = full astern .. 1 = full ahead).
  void axes(double x, double y, double throttle) noexcept;

  [[nodiscard]] const MasterView& master() const noexcept { return master_; }
  [[nodiscard]] uint64_t frames_sent() const noexcept { return sent_; }
  [[nodiscard]] uint64_t sign_failures() const noexcept { return sign_failures_; }

 private:
  struct Outgoing {
    const MessageDef* m = nullptr;
    uint8_t role = 0;
    int64_t last_ms = -1;
    bool dirty = false;
  };
  void queue_request(uint8_t role, uint8_t request) noexcept;
  bool build(const MessageDef& m, std::span<const std::pair<size_t, double>> values, hal::CanFrame& out) noexcept;
  bool build_from_values(const MessageDef& m, hal::CanFrame& out) noexcept;
  [[nodiscard]] double clamp_to_dbc(kernel::Field f, double v) const noexcept;

  ConsoleOptions opt_;
  kernel::crew::Signer* signer_;
  std::array<double, kernel::kFieldCount> value_{};
  std::array<int64_t, kernel::kFieldCount> release_at_ms_{};  // momentary controls
  std::array<Outgoing, 16> out_{};
  size_t out_count_ = 0;
  std::array<std::pair<uint8_t, uint8_t>, 8> requests_{};  // (role, request)
  size_t request_count_ = 0;
  int64_t last_heartbeat_ms_ = -1;
  MasterView master_;
  uint64_t sent_ = 0;
  uint64_t sign_failures_ = 0;
};

// Joystick axis mapping (raw evdev value in [min, max] -> -1..1, with a dead zone).
[[nodiscard]] double normalise_axis(int32_t value, int32_t min, int32_t max, double dead_zone = 0.02) noexcept;

}  // namespace keel::panels_can
