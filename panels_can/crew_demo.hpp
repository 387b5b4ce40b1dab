// The demo crew (`keel run --demo`, `make run`): three consoles played by a script, so a
// newcomer sees the product working with no hardware. Each station is a ConsoleEmulator
// (the protocol side of keel-console: the same encoder, the same SecOC signing with the
// station's key), so what reaches Keel is exactly what three physical consoles send:
//
//   station 1  Officer of the Deck   OodOrders, OodBallast, OodPeriscope, OodTma, heartbeats
//   station 2  Helmsman              HelmSurfaces, HelmThrottle, heartbeats
//   station 3  Weapons Officer       WeaponsTorpedo, WeaponsMissile, the tube and TDC orders, heartbeats
//
// The script (kDemoScript) is a list of timed steps: claims, settings and momentary presses
// on one console, each with the line a narrator prints. From the step that says so, the
// Helmsman follows the OOD's orders by hand, reading only what his console shows (the
// master-state frames: ordered course/depth/speed from MsOod, course/depth/speed from MsNav,
// pitch from MsHelmActual), every kHelmsmanPeriodMs:
//   rudder       = clamp(k_psi * wrap(ordered - course) - k_r * turn rate,   +-rudder_max)
//   pitch order  = clamp(k_z * (depth - ordered) + k_w * depth rate,          +-pitch_max)
//   stern planes = clamp(k_theta * (pitch - pitch order) + k_q * pitch rate, +-planes_max)
//   telegraph    = the bell whose speed (crew eot_speeds_kn) is nearest the ordered speed
// (signs of the generic SSN: positive rudder turns to starboard, positive stern planes dive;
// rates are differences of successive readings, as a person watching the gauges judges them).
// The attack: at periscope depth the OOD raises the scope at high power, trains it down the
// sonar tracker's bearing and marks the contact (bearing and stadimeter range), five times,
// then sends the target motion analysis solution to fire control; the Weapons Officer floods
// tube 1, opens its door, aims on the TDC and fires. The contact comes from the demo's
// scenario (config/demo.toml, compiled in); nobody is told its course, speed or range.
//
// Time is a parameter (now_ms since the demo began); nothing here reads a clock, blocks or
// allocates after construction. The live runner (app/demo_crew.hpp) puts the frames on a CAN
// bus from its own thread; the batch source feeds them to the kernel on the simulated clock.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hal/can/can_frame.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/crew/auth.hpp"
#include "panels_can/console_emulator.hpp"

namespace keel::panels_can {

inline constexpr uint8_t kDemoOodStation = 1;
inline constexpr uint8_t kDemoHelmStation = 2;
inline constexpr uint8_t kDemoWeaponsStation = 3;
inline constexpr int64_t kHelmsmanPeriodMs = 200;

enum class DemoAction : uint8_t {
  kClaim,        // the station claims `role`
  kSet,          // the station sets `field` to `value`
  kPress,        // the station presses the momentary `field`
  kHelmFollows,  // from now on the Helmsman follows the OOD's orders
  kSay,          // narration only
  kTrainScope,   // the OOD trains the periscope onto tracker `value`'s bearing (MsTracker),
                 // relative to the course his console shows (MsNav); nothing when it is not held
};

struct DemoStep {
  double t_s = 0;
  uint8_t station = 0;
  DemoAction action = DemoAction::kSay;
  uint8_t role = 0;
  kernel::Field field = kernel::Field::kRudderDeg;
  double value = 0;
  const char* say = "";  // "" = not narrated
};

// The demo's script, in time order.
std::span<const DemoStep> demo_script() noexcept;

struct HelmsmanGains {
  double k_psi = 0.8;          // deg of rudder per deg of course error
  double k_r = 6.0;            // deg of rudder per deg/s of turn rate ("meet her")
  double rudder_max_deg = 20;
  double k_z = 0.7;            // deg of pitch order per m of depth error
  double k_w = 10.0;           // deg of pitch order per m/s of depth rate
  double pitch_max_deg = 10;
  double k_theta = 1.5;        // deg of stern planes per deg of pitch error
  double k_q = 6.0;            // deg of stern planes per deg/s of pitch rate
  double planes_max_deg = 20;
};

class DemoCrew {
 public:
  static constexpr size_t kMaxOut = 3 * ConsoleEmulator::kMaxOut;
  // `keys`: the keys of stations 1, 2 and 3 (others are ignored). `eot_speeds_kn`: the crew
  // configuration's bell speeds (stop, ahead 1/3 .. flank, back 1/3 .. full).
  // Configure phase; false and `error` when a key is missing or OpenSSL fails.
  bool configure(std::span<const kernel::crew::StationKey> keys, const std::array<double, 9>& eot_speeds_kn,
                 std::string& error);

  void on_frame(const hal::CanFrame& f, int64_t now_ms) noexcept;
  // Runs the script up to now_ms and returns the frames the three consoles send now.
  size_t poll(int64_t now_ms, std::span<hal::CanFrame> out) noexcept;

  // Steps carried out so far (demo_script()[0 .. steps_done())): the narrator prints them.
  [[nodiscard]] size_t steps_done() const noexcept { return next_; }
  [[nodiscard]] bool helmsman_following() const noexcept { return follow_; }
  [[nodiscard]] const ConsoleEmulator& console(uint8_t station) const noexcept { return *emu_[station - 1]; }
  [[nodiscard]] uint64_t frames_sent() const noexcept;
  HelmsmanGains gains;

 private:
  void helmsman(int64_t now_ms) noexcept;
  std::array<kernel::crew::Signer, 3> signers_;
  std::vector<std::unique_ptr<ConsoleEmulator>> emu_;
  std::array<double, 9> eot_speeds_kn_{};
  size_t next_ = 0;
  bool follow_ = false;
  int64_t last_helm_ms_ = -1;
  double last_course_deg_ = 0, last_depth_m_ = 0, last_pitch_deg_ = 0;
  bool have_last_ = false;
};

}  // namespace keel::panels_can
