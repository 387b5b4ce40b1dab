#include "panels_can/crew_demo.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

namespace keel::panels_can {

using kernel::Field;

namespace {

constexpr uint8_t kOod = kDemoOodStation;
constexpr uint8_t kHelm = kDemoHelmStation;
constexpr uint8_t kWeap = kDemoWeaponsStation;

DemoStep claim(double t, uint8_t st, uint8_t role, const char* say) {
  return {t, st, DemoAction::kClaim, role, Field::kRudderDeg, 0, say};
}
DemoStep set(double t, uint8_t st, Field f, double v, const char* say = "") {
  return {t, st, DemoAction::kSet, 0, f, v, say};
}
DemoStep press(double t, uint8_t st, Field f, const char* say = "") {
  return {t, st, DemoAction::kPress, 0, f, 0, say};
}
DemoStep train(double t, uint8_t tracker, const char* say) {
  return {t, kOod, DemoAction::kTrainScope, 0, Field::kPeriscopeAzimuthDeg, static_cast<double>(tracker), say};
}

// Starts at 50 m, course 000, 8 kn (keel run --demo's initial state); the merchant of
// config/demo.toml is 7 km to the north-east, heading south-west at 10 kn.
const DemoStep kScript[] = {
    claim(0.5, kOod, kRoleOod, "OOD (station 1) takes the deck"),
    claim(0.7, kHelm, kRoleHelm, "Helmsman (station 2) takes the helm"),
    claim(0.9, kWeap, kRoleWeapons, "Weapons Officer (station 3) takes the weapons panel"),
    set(3.0, kOod, Field::kOrderedDepthM, 14.0, "OOD: make your depth 14 m, periscope depth"),
    set(3.0, kOod, Field::kOrderedCourseDeg, 90.0, "OOD: steer course 090"),
    set(3.0, kOod, Field::kOrderedSpeedKn, 9.87, "OOD: ahead standard (9.9 kn)"),
    {4.0, kHelm, DemoAction::kHelmFollows, 0, Field::kRudderDeg, 0,
     "Helmsman: 14 m, 090, ahead standard, aye (follows the orders by hand)"},
    set(275.0, kOod, Field::kOrderedSpeedKn, 5.92, "OOD: ahead two thirds (5.9 kn): slow for the periscope"),
    set(280.0, kOod, Field::kPeriscope, 1.0, "OOD: up periscope"),
    set(280.0, kOod, Field::kPeriscopeZoom, 1.0, "OOD: high power (6x, 8 deg field)"),
    set(285.0, kWeap, Field::kTube, 1.0),
    press(285.0, kWeap, Field::kTubeFlood, "Weapons: flood tube 1"),
    train(300.0, 1, "OOD: sonar holds a contact (tracker 1): train the scope down its bearing"),
    press(302.0, kOod, Field::kPeriscopeMark, "OOD: bearing, range... mark! (stadimeter on the masthead)"),
    press(315.0, kWeap, Field::kTubeDoorOpen, "Weapons: open the muzzle door, tube 1"),
    train(330.0, 1, ""),
    press(332.0, kOod, Field::kPeriscopeMark, "OOD: mark! (second observation)"),
    train(360.0, 1, ""),
    press(362.0, kOod, Field::kPeriscopeMark, "OOD: mark! (third)"),
    train(390.0, 1, ""),
    press(392.0, kOod, Field::kPeriscopeMark, "OOD: mark! (fourth)"),
    train(420.0, 1, ""),
    press(422.0, kOod, Field::kPeriscopeMark, "OOD: mark! (fifth)"),
    press(430.0, kOod, Field::kSolutionSend, "OOD: the solution is good: send it to fire control"),
    set(432.0, kWeap, Field::kTorpedoAim, 1.0, "Weapons: aim on the TDC, 55 kn, 10 m"),
    set(432.0, kWeap, Field::kTorpedoSpeedKn, 55.0),
    set(432.0, kWeap, Field::kTorpedoDepthM, 10.0),
    press(436.0, kWeap, Field::kTorpedoFire, "Weapons: fire tube 1!"),
    set(610.0, kOod, Field::kPeriscope, 0.0, "OOD: down periscope"),
    set(612.0, kOod, Field::kOrderedDepthM, 60.0, "OOD: make your depth 60 m"),
    set(612.0, kOod, Field::kOrderedCourseDeg, 180.0, "OOD: steer 180"),
    set(612.0, kOod, Field::kOrderedSpeedKn, 9.87, "OOD: ahead standard"),
    {900.0, 0, DemoAction::kSay, 0, Field::kRudderDeg, 0,
     "end of the script: the crew holds 60 m, 180 (Ctrl-C for the summary)"},
};

double wrap180(double a) noexcept {
  a = std::fmod(a + 180.0, 360.0);
  if (a < 0) a += 360.0;
  return a - 180.0;
}

}  // namespace

std::span<const DemoStep> demo_script() noexcept { return kScript; }

bool DemoCrew::configure(std::span<const kernel::crew::StationKey> keys, const std::array<double, 9>& eot_speeds_kn,
                         std::string& error) {
  eot_speeds_kn_ = eot_speeds_kn;
  emu_.clear();
  for (uint8_t st = 1; st <= 3; ++st) {
    const auto k = std::find_if(keys.begin(), keys.end(), [&](const auto& sk) { return sk.id == st; });
    if (k == keys.end()) {
      error = "demo crew: no key for station " + std::to_string(st);
      return false;
    }
    if (!signers_[st - 1u].configure(st, k->key, error)) return false;
    ConsoleOptions opt;
    opt.station = st;
    opt.roles = static_cast<uint8_t>(1u << (st == kOod ? kRoleOod : st == kHelm ? kRoleHelm : kRoleWeapons));
    emu_.push_back(std::make_unique<ConsoleEmulator>(opt, &signers_[st - 1u]));
  }
  return true;
}

uint64_t DemoCrew::frames_sent() const noexcept {
  uint64_t n = 0;
  for (const auto& e : emu_) n += e->frames_sent();
  return n;
}

void DemoCrew::on_frame(const hal::CanFrame& f, int64_t now_ms) noexcept {
  for (auto& e : emu_) e->on_frame(f, now_ms);
}

void DemoCrew::helmsman(int64_t now_ms) noexcept {
  if (last_helm_ms_ >= 0 && now_ms - last_helm_ms_ < kHelmsmanPeriodMs) return;
  ConsoleEmulator& h = *emu_[kHelm - 1];
  const MasterView& m = h.master();
  const double dt_s = last_helm_ms_ < 0 ? 0.0 : static_cast<double>(now_ms - last_helm_ms_) / 1000.0;
  last_helm_ms_ = now_ms;
  if (!h.holds(kRoleHelm)) return;
  double r_dps = 0, w_mps = 0, q_dps = 0;
  if (have_last_ && dt_s > 0) {
    r_dps = wrap180(m.course_deg - last_course_deg_) / dt_s;
    w_mps = (m.depth_m - last_depth_m_) / dt_s;
    q_dps = (m.pitch_deg - last_pitch_deg_) / dt_s;
  }
  last_course_deg_ = m.course_deg;
  last_depth_m_ = m.depth_m;
  last_pitch_deg_ = m.pitch_deg;
  have_last_ = true;
  const auto& c = m.controls;
  const HelmsmanGains& g = gains;
  const double course_err = wrap180(c[static_cast<size_t>(Field::kOrderedCourseDeg)] - m.course_deg);
  const double rudder = std::clamp(g.k_psi * course_err - g.k_r * r_dps, -g.rudder_max_deg, g.rudder_max_deg);
  const double depth_err = m.depth_m - c[static_cast<size_t>(Field::kOrderedDepthM)];  // > 0: too deep
  const double pitch_order = std::clamp(g.k_z * depth_err + g.k_w * w_mps, -g.pitch_max_deg, g.pitch_max_deg);
  const double planes =
      std::clamp(g.k_theta * (m.pitch_deg - pitch_order) + g.k_q * q_dps, -g.planes_max_deg, g.planes_max_deg);
  const double speed = c[static_cast<size_t>(Field::kOrderedSpeedKn)];
  size_t bell = 0;
  for (size_t i = 1; i < eot_speeds_kn_.size(); ++i) {
    if (std::fabs(eot_speeds_kn_[i] - speed) < std::fabs(eot_speeds_kn_[bell] - speed)) bell = i;
  }
  // A helmsman moves a wheel in steps he can read: half a degree.
  h.set(Field::kRudderDeg, std::round(rudder * 2.0) / 2.0);
  h.set(Field::kSternPlanesDeg, std::round(planes * 2.0) / 2.0);
  h.set(Field::kEot, static_cast<double>(bell));
}

size_t DemoCrew::poll(int64_t now_ms, std::span<hal::CanFrame> out) noexcept {
  const auto script = demo_script();
  while (next_ < script.size() && static_cast<double>(now_ms) >= script[next_].t_s * 1000.0) {
    const DemoStep& s = script[next_++];
    if (s.station < 1 || s.station > emu_.size()) continue;
    ConsoleEmulator& e = *emu_[s.station - 1u];
    switch (s.action) {
      case DemoAction::kClaim:
        e.claim(s.role);
        break;
      case DemoAction::kSet:
        e.set(s.field, s.value);
        break;
      case DemoAction::kPress:
        e.press(s.field, now_ms);
        break;
      case DemoAction::kHelmFollows:
        follow_ = true;
        break;
      case DemoAction::kSay:
        break;
      case DemoAction::kTrainScope: {
        const MasterView& m = e.master();
        const auto k = static_cast<size_t>(s.value) - 1;
        if (k < m.trackers.size() && m.trackers[k].held) {
          double rel = std::fmod(m.trackers[k].bearing_deg - m.course_deg, 360.0);
          if (rel < 0) rel += 360.0;
          e.set(Field::kPeriscopeAzimuthDeg, rel);
        }
        break;
      }
    }
  }
  if (follow_) helmsman(now_ms);
  size_t n = 0;
  for (auto& e : emu_) n += e->poll(now_ms, out.subspan(n));
  return n;
}

}  // namespace keel::panels_can
