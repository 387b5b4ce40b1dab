#include "app/trials.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include <nlohmann/json.hpp>

#include "dynamics/model.hpp"

namespace keel::app {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// One boat on a steady straight run, stepped as kernel::Vehicle steps it.
struct Run {
  dynamics::Model model;
  dynamics::State s;
  dynamics::Orders o;
  double dt = 0.1, t = 0;
  double heading0 = 0, last_heading = 0, change_deg = 0;  // unwrapped heading change
  double depth0 = 0;
  int faults = 0;
  Run(const dynamics::VehicleParams& p, double rpm, double depth_m, double rate_hz) : model(p) {
    dt = 1.0 / rate_hz;
    s.pos_ned_m = {0, 0, depth_m};
    s.nu[0] = rpm * p.speed_per_rpm_mps;
    s.rpm = rpm;
    o.rpm = rpm;
    depth0 = depth_m;
  }
  void tick() {
    model.actuate(s, o, dt);
    (void)model.update_tanks(s, o, dt);
    if (model.advance(s, dt) != dynamics::StepStatus::kOk) ++faults;
    t += dt;
    const double h = dynamics::euler_zyx(s.q_ned_body).heading_rad;
    double d = h - last_heading;
    if (d > kPi) d -= 2 * kPi;
    if (d < -kPi) d += 2 * kPi;
    change_deg += d / kDeg;
    last_heading = h;
  }
  // Runs until `done` or `limit_s` more seconds.
  void until(const std::function<bool()>& done, double limit_s) {
    const double end = t + limit_s;
    while (t < end && !done()) tick();
  }
  [[nodiscard]] dynamics::EulerZyx e() const { return dynamics::euler_zyx(s.q_ned_body); }
  [[nodiscard]] double speed() const { return s.nu.head<3>().norm(); }
};

TurningCircle turning_circle(const dynamics::VehicleParams& p, double rpm, double depth, double hz,
                             double rudder_deg, int& faults) {
  Run r(p, rpm, depth, hz);
  TurningCircle tc;
  tc.rudder_deg = rudder_deg;
  tc.approach_speed_mps = r.speed();
  const double u0 = r.speed();
  const double limit = 400.0 * p.length_m / std::max(u0, 0.1);
  r.o.rudder_rad = rudder_deg * kDeg;
  const double sign = rudder_deg >= 0 ? 1.0 : -1.0;
  r.until([&] { return sign * r.change_deg >= 90.0; }, limit);
  tc.advance_90_m = r.s.pos_ned_m.x();
  tc.transfer_90_m = sign * r.s.pos_ned_m.y();
  tc.time_90_s = r.t;
  r.until([&] { return sign * r.change_deg >= 180.0; }, limit);
  tc.advance_180_m = r.s.pos_ned_m.x();
  tc.tactical_diameter_m = sign * r.s.pos_ned_m.y();
  tc.time_180_s = r.t;
  r.until([&] { return sign * r.change_deg >= 720.0; }, limit);
  const auto e = r.e();
  const double rate = std::fabs(r.s.nu[5]);
  tc.steady_speed_mps = r.speed();
  tc.steady_diameter_m = rate > 1e-9 ? 2.0 * r.speed() / rate : 0.0;
  tc.speed_loss_pct = 100.0 * (1.0 - r.speed() / u0);
  tc.drift_angle_deg = sign * std::atan2(-r.s.nu[1], r.s.nu[0]) / kDeg;
  tc.steady_yaw_rate_dps = r.s.nu[5] / kDeg;
  tc.heel_deg = e.roll_rad / kDeg;
  tc.pitch_deg = e.pitch_rad / kDeg;
  tc.depth_change_m = r.s.pos_ned_m.z() - r.depth0;
  faults += r.faults;
  return tc;
}

ZigZag zig_zag(const dynamics::VehicleParams& p, double rpm, double depth, double hz, double rudder_deg,
               double psi_deg, int& faults) {
  Run r(p, rpm, depth, hz);
  ZigZag z;
  z.rudder_deg = rudder_deg;
  z.heading_deg = psi_deg;
  const double limit = 200.0 * p.length_m / std::max(r.speed(), 0.1);
  r.o.rudder_rad = rudder_deg * kDeg;
  r.until([&] { return r.change_deg >= psi_deg; }, limit);
  z.initial_turning_time_s = r.t;
  const double t1 = r.t;
  r.o.rudder_rad = -rudder_deg * kDeg;
  double peak = r.change_deg, t_peak = r.t;
  r.until(
      [&] {
        if (r.change_deg > peak) {
          peak = r.change_deg;
          t_peak = r.t;
        }
        return r.change_deg <= -psi_deg;
      },
      limit);
  z.first_overshoot_deg = peak - psi_deg;
  z.first_overshoot_time_s = t_peak - t1;
  const double t2 = r.t;
  r.o.rudder_rad = rudder_deg * kDeg;
  double trough = r.change_deg, t_trough = r.t;
  r.until(
      [&] {
        if (r.change_deg < trough) {
          trough = r.change_deg;
          t_trough = r.t;
        }
        return r.change_deg >= psi_deg;
      },
      limit);
  z.second_overshoot_deg = -psi_deg - trough;
  z.second_overshoot_time_s = t_trough - t2;
  faults += r.faults;
  return z;
}

VerticalZigZag vertical_zig_zag(const dynamics::VehicleParams& p, double rpm, double depth, double hz,
                                double planes_deg, double theta_deg, int& faults) {
  Run r(p, rpm, depth, hz);
  VerticalZigZag v;
  v.planes_deg = planes_deg;
  v.pitch_deg = theta_deg;
  const double limit = 100.0 * p.length_m / std::max(r.speed(), 0.1);
  auto pitch = [&] { return r.e().pitch_rad / kDeg; };
  r.o.stern_planes_rad = planes_deg * kDeg;  // dive: nose down, pitch negative
  r.until([&] { return pitch() <= -theta_deg; }, limit);
  const double t1 = r.t;
  const double z1 = r.s.pos_ned_m.z();
  r.o.stern_planes_rad = -planes_deg * kDeg;
  double min_pitch = pitch(), max_depth = z1, t_peak = r.t;
  r.until(
      [&] {
        if (pitch() < min_pitch) {
          min_pitch = pitch();
          t_peak = r.t;
        }
        max_depth = std::max(max_depth, r.s.pos_ned_m.z());
        return pitch() >= theta_deg;
      },
      limit);
  v.first_pitch_overshoot_deg = -theta_deg - min_pitch;
  v.first_overshoot_time_s = t_peak - t1;
  v.first_depth_overshoot_m = max_depth - z1;
  const double z2 = r.s.pos_ned_m.z();
  r.o.stern_planes_rad = planes_deg * kDeg;
  double max_pitch = pitch(), min_depth = z2;
  r.until(
      [&] {
        max_pitch = std::max(max_pitch, pitch());
        min_depth = std::min(min_depth, r.s.pos_ned_m.z());
        return pitch() <= -theta_deg;
      },
      limit);
  v.second_pitch_overshoot_deg = max_pitch - theta_deg;
  v.second_depth_overshoot_m = z2 - min_depth;
  faults += r.faults;
  return v;
}

PullOut pull_out(const dynamics::VehicleParams& p, double rpm, double depth, double hz, double rudder_deg,
                 int& faults) {
  PullOut po;
  po.rudder_deg = rudder_deg;
  for (double sign : {1.0, -1.0}) {
    Run r(p, rpm, depth, hz);
    const double lu = p.length_m / std::max(r.speed(), 0.1);
    r.o.rudder_rad = sign * rudder_deg * kDeg;
    r.until([&] { return sign * r.change_deg >= 540.0; }, 400.0 * lu);
    const double steady = r.s.nu[5] / kDeg;
    r.o.rudder_rad = 0.0;
    r.until([] { return false; }, 120.0 * lu);
    if (sign > 0) {
      po.steady_yaw_rate_dps = steady;
      po.residual_yaw_rate_dps = r.s.nu[5] / kDeg;
    } else {
      po.residual_yaw_rate_port_dps = r.s.nu[5] / kDeg;
    }
    faults += r.faults;
  }
  return po;
}

std::vector<SpiralPoint> spiral(const dynamics::VehicleParams& p, double rpm, double depth, double hz,
                                double hold_s, int& faults) {
  const double lim = p.actuators.rudder_limit_rad / kDeg;
  std::vector<double> angles;
  for (double a : {1.0, 0.8, 0.6, 0.4, 0.2, 0.1, 0.05, 0.0, -0.05, -0.1, -0.2, -0.4, -0.6, -0.8, -1.0})
    angles.push_back(std::round(a * lim * 10.0) / 10.0);
  for (double a : {-0.4, -0.1, 0.0, 0.1, 0.4, 1.0}) angles.push_back(std::round(a * lim * 10.0) / 10.0);
  Run r(p, rpm, depth, hz);
  std::vector<SpiralPoint> out;
  for (double a : angles) {
    r.o.rudder_rad = a * kDeg;
    r.until([] { return false; }, hold_s);
    out.push_back({a, r.s.nu[5] / kDeg});
  }
  faults += r.faults;
  return out;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

TrialResults run_trials(const dynamics::VehicleParams& p, const std::string& name, const TrialSettings& st) {
  TrialResults r;
  r.vehicle = name;
  r.length_m = p.length_m;
  r.approach_rpm = st.rpm > 0 ? std::min(st.rpm, p.max_rpm) : 0.75 * p.max_rpm;
  r.approach_speed_mps = r.approach_rpm * p.speed_per_rpm_mps;
  r.depth_m = st.depth_m;
  r.rate_hz = st.rate_hz;
  const double rpm = r.approach_rpm, d = st.depth_m, hz = st.rate_hz;
  const double lim = p.actuators.rudder_limit_rad / kDeg;
  r.turn = turning_circle(p, rpm, d, hz, std::min(st.turn_rudder_deg, lim), r.faults);
  r.turn_max = turning_circle(p, rpm, d, hz, lim, r.faults);
  r.zz10 = zig_zag(p, rpm, d, hz, std::min(10.0, lim), 10.0, r.faults);
  r.zz20 = zig_zag(p, rpm, d, hz, std::min(20.0, lim), 20.0, r.faults);
  r.vzz = vertical_zig_zag(p, rpm, d, hz, std::min(10.0, p.actuators.stern_planes_limit_rad / kDeg), 10.0,
                           r.faults);
  r.pull_out = pull_out(p, rpm, d, hz, std::min(st.turn_rudder_deg, lim), r.faults);
  const double hold = st.spiral_hold_s > 0 ? st.spiral_hold_s : 30.0 * p.length_m / std::max(r.approach_speed_mps, 0.1);
  r.spiral = spiral(p, rpm, d, hz, hold, r.faults);
  return r;
}

std::string trials_table(const TrialResults& r) {
  const double L = r.length_m;
  std::string s;
  auto row = [&](const std::string& what, const std::string& value, const std::string& note = "") {
    char b[256];
    std::snprintf(b, sizeof b, "  %-44s %14s  %s\n", what.c_str(), value.c_str(), note.c_str());
    s += b;
  };
  auto m_l = [&](double m) { return fmt("%.0f m", m) + fmt(" (%.2f L)", m / L); };
  s += "Manoeuvring trials: " + r.vehicle + "\n";
  s += fmt("  L = %.1f m, ", L) + fmt("approach %.0f rpm", r.approach_rpm) +
       fmt(" = %.2f m/s", r.approach_speed_mps) + fmt(" (%.1f kn)", r.approach_speed_mps / 0.514444) +
       fmt(", depth %.0f m", r.depth_m) + fmt(", %.0f Hz\n", r.rate_hz);
  for (const TurningCircle* t : {&r.turn, &r.turn_max}) {
    s += fmt("Turning circle, %.0f deg rudder\n", t->rudder_deg);
    row("advance at 90 deg", m_l(t->advance_90_m), fmt("t = %.0f s", t->time_90_s));
    row("transfer at 90 deg", m_l(t->transfer_90_m));
    row("advance at 180 deg", m_l(t->advance_180_m));
    row("tactical diameter (transfer at 180 deg)", m_l(t->tactical_diameter_m), fmt("t = %.0f s", t->time_180_s));
    row("steady turning diameter", m_l(t->steady_diameter_m), "2 U / r after 720 deg");
    row("speed loss in the turn", fmt("%.1f %%", t->speed_loss_pct), fmt("%.2f m/s steady", t->steady_speed_mps));
    row("drift angle", fmt("%.1f deg", t->drift_angle_deg));
    row("steady yaw rate", fmt("%.2f deg/s", t->steady_yaw_rate_dps));
    row("heel / pitch in the turn", fmt("%.1f", t->heel_deg) + fmt(" / %.1f deg", t->pitch_deg));
    row("depth change at 720 deg (planes 0)", fmt("%+.0f m", t->depth_change_m));
  }
  for (const ZigZag* z : {&r.zz10, &r.zz20}) {
    s += fmt("Zig-zag %.0f", z->rudder_deg) + fmt("/%.0f\n", z->heading_deg);
    row("initial turning time", fmt("%.0f s", z->initial_turning_time_s));
    row("first overshoot", fmt("%.1f deg", z->first_overshoot_deg), fmt("%.0f s after the reversal", z->first_overshoot_time_s));
    row("second overshoot", fmt("%.1f deg", z->second_overshoot_deg), fmt("%.0f s after the reversal", z->second_overshoot_time_s));
  }
  s += fmt("Vertical zig-zag %.0f", r.vzz.planes_deg) + fmt("/%.0f (stern planes, pitch)\n", r.vzz.pitch_deg);
  row("first pitch overshoot", fmt("%.1f deg", r.vzz.first_pitch_overshoot_deg), fmt("%.0f s after the reversal", r.vzz.first_overshoot_time_s));
  row("second pitch overshoot", fmt("%.1f deg", r.vzz.second_pitch_overshoot_deg));
  row("first depth overshoot", fmt("%.1f m", r.vzz.first_depth_overshoot_m), "beyond the depth at the reversal");
  row("second depth overshoot", fmt("%.1f m", r.vzz.second_depth_overshoot_m));
  s += fmt("Pull-out from a %.0f deg turn\n", r.pull_out.rudder_deg);
  row("steady yaw rate before", fmt("%.3f deg/s", r.pull_out.steady_yaw_rate_dps));
  row("residual yaw rate, starboard / port", fmt("%.3f", r.pull_out.residual_yaw_rate_dps) + fmt(" / %.3f", r.pull_out.residual_yaw_rate_port_dps),
      "deg/s, 120 L/U after centring (0: stable)");
  s += "Direct spiral (rudder deg -> steady yaw rate deg/s)\n";
  for (const auto& sp : r.spiral) row(fmt("rudder %+.1f deg", sp.rudder_deg), fmt("%+.3f", sp.yaw_rate_dps));
  if (r.faults) s += fmt("  FAULTS: %.0f non-finite steps\n", r.faults);
  return s;
}

std::string trials_json(const TrialResults& r) {
  nlohmann::ordered_json j;
  j["vehicle"] = r.vehicle;
  j["length_m"] = r.length_m;
  j["approach_rpm"] = r.approach_rpm;
  j["approach_speed_mps"] = r.approach_speed_mps;
  j["depth_m"] = r.depth_m;
  j["rate_hz"] = r.rate_hz;
  auto turn = [&](const TurningCircle& t) {
    const double L = r.length_m;
    return nlohmann::ordered_json{{"rudder_deg", t.rudder_deg},
                                  {"advance_90_m", t.advance_90_m},
                                  {"transfer_90_m", t.transfer_90_m},
                                  {"advance_180_m", t.advance_180_m},
                                  {"tactical_diameter_m", t.tactical_diameter_m},
                                  {"tactical_diameter_L", t.tactical_diameter_m / L},
                                  {"steady_diameter_m", t.steady_diameter_m},
                                  {"steady_diameter_L", t.steady_diameter_m / L},
                                  {"steady_speed_mps", t.steady_speed_mps},
                                  {"speed_loss_pct", t.speed_loss_pct},
                                  {"drift_angle_deg", t.drift_angle_deg},
                                  {"steady_yaw_rate_dps", t.steady_yaw_rate_dps},
                                  {"heel_deg", t.heel_deg},
                                  {"pitch_deg", t.pitch_deg},
                                  {"depth_change_m", t.depth_change_m},
                                  {"time_90_s", t.time_90_s},
                                  {"time_180_s", t.time_180_s}};
  };
  j["turning_circle"] = turn(r.turn);
  j["turning_circle_max_rudder"] = turn(r.turn_max);
  auto zz = [](const ZigZag& z) {
    return nlohmann::ordered_json{{"rudder_deg", z.rudder_deg},
                                  {"heading_deg", z.heading_deg},
                                  {"initial_turning_time_s", z.initial_turning_time_s},
                                  {"first_overshoot_deg", z.first_overshoot_deg},
                                  {"first_overshoot_time_s", z.first_overshoot_time_s},
                                  {"second_overshoot_deg", z.second_overshoot_deg},
                                  {"second_overshoot_time_s", z.second_overshoot_time_s}};
  };
  j["zig_zag_10_10"] = zz(r.zz10);
  j["zig_zag_20_20"] = zz(r.zz20);
  j["vertical_zig_zag"] = {{"planes_deg", r.vzz.planes_deg},
                           {"pitch_deg", r.vzz.pitch_deg},
                           {"first_pitch_overshoot_deg", r.vzz.first_pitch_overshoot_deg},
                           {"second_pitch_overshoot_deg", r.vzz.second_pitch_overshoot_deg},
                           {"first_depth_overshoot_m", r.vzz.first_depth_overshoot_m},
                           {"second_depth_overshoot_m", r.vzz.second_depth_overshoot_m},
                           {"first_overshoot_time_s", r.vzz.first_overshoot_time_s}};
  j["pull_out"] = {{"rudder_deg", r.pull_out.rudder_deg},
                   {"steady_yaw_rate_dps", r.pull_out.steady_yaw_rate_dps},
                   {"residual_yaw_rate_dps", r.pull_out.residual_yaw_rate_dps},
                   {"residual_yaw_rate_port_dps", r.pull_out.residual_yaw_rate_port_dps}};
  nlohmann::ordered_json sp = nlohmann::ordered_json::array();
  for (const auto& x : r.spiral) sp.push_back({{"rudder_deg", x.rudder_deg}, {"yaw_rate_dps", x.yaw_rate_dps}});
  j["spiral"] = sp;
  j["faults"] = r.faults;
  return j.dump(2);
}

}  // namespace keel::app
