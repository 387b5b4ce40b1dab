#include "kernel/vehicle.hpp"

#include "kernel/crew/wire.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace keel::kernel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kKnot = 1852.0 / 3600.0;

}  // namespace

Vehicle::Vehicle(const dynamics::VehicleParams& params, const VehicleInitial& init,
                 const dynamics::NedOrigin& origin, const ControlState& controls, OwnShip& own,
                 Rejections& rejections, const dynamics::WaveField* waves)
    : model_(params),
      origin_(origin),
      controls_(controls),
      own_(own),
      rejections_(rejections),
      fault_reason_(rejections.reason("vehicle.non_finite_state")) {
  state_.pos_ned_m = {init.north_m, init.east_m, init.depth_m};
  state_.q_ned_body =
      dynamics::quat_from_euler(init.roll_deg * kDeg, init.pitch_deg * kDeg, init.heading_deg * kDeg);
  state_.nu.setZero();
  state_.nu[0] = init.speed_mps;
  state_.rpm = std::clamp(init.rpm, -params.max_rpm, params.max_rpm);
  state_.mbt_fwd_level = std::clamp(init.mbt_fwd_level, 0.0, 1.0);
  state_.mbt_aft_level = std::clamp(init.mbt_aft_level, 0.0, 1.0);
  model_.set_tank_levels(state_.mbt_fwd_level, state_.mbt_aft_level);
  model_.set_waves(waves);
  model_.sample_surface(state_, 0.0);
  ordered_rpm_ = state_.rpm;
  last_eot_ = controls.get(Field::kEot);
  last_rpm_field_ = controls.get(Field::kRpm);
  last_vel_ned_ = state_.q_ned_body.toRotationMatrix() * state_.nu.head<3>();
  TickContext ctx;
  publish(ctx);
}

void Vehicle::actuate(const TickContext& ctx) noexcept {
  // Orders from the control positions (the crew arbiter has settled them this tick).
  const double eot = controls_.get(Field::kEot);
  const double rpm_field = controls_.get(Field::kRpm);
  if (eot != last_eot_) {
    const auto& table = model_.params().actuators.eot_rpm;
    const double idx = std::clamp(std::round(eot), 0.0, static_cast<double>(table.size() - 1));
    if (std::isfinite(eot)) ordered_rpm_ = table[static_cast<size_t>(idx)];
    last_eot_ = eot;
  }
  if (rpm_field != last_rpm_field_) {  // an explicit rpm order wins over the telegraph
    if (std::isfinite(rpm_field)) ordered_rpm_ = rpm_field;
    last_rpm_field_ = rpm_field;
  }
  orders_.rudder_rad = controls_.get(Field::kRudderDeg) * kDeg;
  orders_.stern_planes_rad = controls_.get(Field::kSternPlanesDeg) * kDeg;
  orders_.fairwater_planes_rad = controls_.get(Field::kFairwaterPlanesDeg) * kDeg;
  orders_.rpm = ordered_rpm_;
  orders_.vent_fwd = controls_.get(Field::kMbtVentFwd) >= 0.5;
  orders_.vent_aft = controls_.get(Field::kMbtVentAft) >= 0.5;
  orders_.blow = controls_.get(Field::kBlow) >= 0.5;
  if (fault_) return;  // held: nothing moves
  model_.actuate(state_, orders_, ctx.dt_s);
}

void Vehicle::on_input(const InputView& in, const TickContext& /*ctx*/) noexcept {
  if (in.header.kind != InputKind::kFault) return;
  crew::Fault f;
  if (crew::decode_fault(in.bytes, f) == crew::DecodeResult::kOk && f.type == crew::FaultType::kNonFiniteState) {
    inject_non_finite_ = true;  // malformed kFault inputs are the arbiter's to refuse
  }
}

void Vehicle::step(const TickContext& ctx) noexcept {
  if (inject_non_finite_) {
    inject_non_finite_ = false;
    if (!fault_) state_.nu[2] = std::numeric_limits<double>::quiet_NaN();  // held: nothing to inject into
  }
  if (!fault_) {
    (void)model_.update_tanks(state_, orders_, ctx.dt_s);
    // The sea this tick: sampled at mid-tick over the stations (no-op when calm).
    model_.sample_surface(state_, static_cast<double>(ctx.sim_time_ns) * 1e-9 + 0.5 * ctx.dt_s);
    if (model_.advance(state_, ctx.dt_s) != dynamics::StepStatus::kOk) {
      fault_ = true;
      ++fault_events_;
      rejections_.count(fault_reason_, ctx.tick, 0, "vehicle held: non-finite or runaway state");
    }
  }
  publish(ctx);
}

void Vehicle::publish(const TickContext& ctx) noexcept {
  OwnShip& o = own_;
  o.t_sample_ns = ctx.sim_time_ns + ctx.dt_ns;
  o.pos_ned_m = {state_.pos_ned_m.x(), state_.pos_ned_m.y(), state_.pos_ned_m.z()};
  // Geodetic from the tangent plane, then ECEF on the ellipsoid at alt = -depth (the sea
  // surface is the ellipsoid, dynamics/frames.hpp).
  const dynamics::Geodetic g = dynamics::ecef_to_geodetic(origin_.ecef_from_ned(state_.pos_ned_m));
  o.lat_deg = g.lat_rad / kDeg;
  o.lon_deg = g.lon_rad / kDeg;
  o.alt_m = -state_.pos_ned_m.z();
  const dynamics::Vec3 ecef = dynamics::geodetic_to_ecef({g.lat_rad, g.lon_rad, o.alt_m});
  o.pos_ecef_m = {ecef.x(), ecef.y(), ecef.z()};
  const auto e = dynamics::euler_zyx(state_.q_ned_body);
  o.roll_rad = e.roll_rad;
  o.pitch_rad = e.pitch_rad;
  o.heading_rad = e.heading_rad;
  const auto& q = state_.q_ned_body;
  o.q_ned_body = {q.w(), q.x(), q.y(), q.z()};
  const dynamics::Mat3 r = q.toRotationMatrix();
  const Eigen::Vector3d vel_ned = r * state_.nu.head<3>();
  o.vel_body_mps = {state_.nu[0], state_.nu[1], state_.nu[2]};
  o.vel_ned_mps = {vel_ned.x(), vel_ned.y(), vel_ned.z()};
  if (ctx.dt_s > 0) {
    const Eigen::Vector3d acc = (vel_ned - last_vel_ned_) / ctx.dt_s;
    o.accel_ned_mps2 = {acc.x(), acc.y(), acc.z()};
  }
  last_vel_ned_ = vel_ned;
  o.rate_body_rps = {state_.nu[3], state_.nu[4], state_.nu[5]};
  o.rudder_rad = state_.rudder_rad;
  o.stern_planes_rad = state_.stern_planes_rad;
  o.fairwater_planes_rad = state_.fairwater_planes_rad;
  o.rpm = state_.rpm;
  o.mbt_fwd_level = state_.mbt_fwd_level;
  o.mbt_aft_level = state_.mbt_aft_level;
  const auto hs = model_.hydrostatics(state_.pos_ned_m.z(), r);
  o.buoyancy_n = hs.buoyancy_n;
  o.weight_n = model_.weight_n();
  o.speed_mps = state_.nu.head<3>().norm();
  o.surfaced = hs.submerged_fraction < 0.999;
  o.fault = fault_;
}

void Vehicle::hash_state(StateHasher& h) const noexcept {
  for (int i = 0; i < 3; ++i) h.f64(state_.pos_ned_m[i]);
  h.f64(state_.q_ned_body.w());
  h.f64(state_.q_ned_body.x());
  h.f64(state_.q_ned_body.y());
  h.f64(state_.q_ned_body.z());
  for (int i = 0; i < 6; ++i) h.f64(state_.nu[i]);
  h.f64(state_.mbt_fwd_level);
  h.f64(state_.mbt_aft_level);
  h.f64(state_.rudder_rad);
  h.f64(state_.stern_planes_rad);
  h.f64(state_.fairwater_planes_rad);
  h.f64(state_.rudder_servo_rad);
  h.f64(state_.stern_planes_servo_rad);
  h.f64(state_.fairwater_planes_servo_rad);
  h.f64(state_.rpm);
  h.f64(ordered_rpm_);
  h.f64(last_eot_);
  h.f64(last_rpm_field_);
  h.boolean(fault_);
  h.boolean(inject_non_finite_);
  h.u64(fault_events_);
}

void Vehicle::status(StatusFigures& out) const noexcept {
  out.add("depth_m", state_.pos_ned_m.z(), "%.1f");
  out.add("hdg", dynamics::euler_zyx(state_.q_ned_body).heading_rad / kDeg, "%05.1f");
  out.add("kn", state_.nu.head<3>().norm() / kKnot, "%.1f");
  if (fault_) out.add("VEHICLE_FAULT", 1.0, "%.0f");
}

}  // namespace keel::kernel
