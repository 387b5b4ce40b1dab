// Own-ship Entity State (see own_entity.hpp).
#include "net/dis/own_entity.hpp"

#include <cmath>

#include "dynamics/frames.hpp"

namespace keel::net::dis {

namespace {
Vec3f to_f(const Vec3& v) noexcept {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
bool finite3(const std::array<double, 3>& a) noexcept {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}
}  // namespace

OwnEntity::OwnEntity(const DisConfig& cfg) : cfg_(cfg) {}

SendReason OwnEntity::update(const kernel::OwnShip& own, bool frozen, int64_t tick_time_ns,
                              EntityState& out) noexcept {
  using dynamics::Vec3;
  const Vec3 pos(own.pos_ecef_m[0], own.pos_ecef_m[1], own.pos_ecef_m[2]);
  // No own ship yet (nobody wrote it) or a non-finite sample: nothing sensible to send.
  if (!(pos.norm() > 6.0e6) || !finite3(own.pos_ecef_m) || !finite3(own.vel_ned_mps) ||
      !finite3(own.accel_ned_mps2) || !finite3(own.rate_body_rps) || !finite3(own.vel_body_mps) ||
      !std::isfinite(own.lat_deg) || !std::isfinite(own.lon_deg) || !std::isfinite(own.roll_rad) ||
      !std::isfinite(own.pitch_rad) || !std::isfinite(own.heading_rad)) {
    ++invalid_;
    return SendReason::kNone;
  }
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double lat = own.lat_deg * kDeg, lon = own.lon_deg * kDeg;
  const dynamics::Mat3 r_ecef_ned = dynamics::r_ned_from_ecef(lat, lon).transpose();
  const dynamics::Euler ned{own.roll_rad, own.pitch_rad, own.heading_rad};
  const dynamics::Mat3 r_ned_body = dynamics::r_ned_from_body(ned);
  const dynamics::Mat3 r_ecef_body = r_ecef_ned * r_ned_body;
  const dynamics::Euler dis = dynamics::euler_from_r_ned_from_body(r_ecef_body);
  const Vec3 w_body(own.rate_body_rps[0], own.rate_body_rps[1], own.rate_body_rps[2]);
  const Vec3 vel_ecef = r_ecef_ned * Vec3(own.vel_ned_mps[0], own.vel_ned_mps[1], own.vel_ned_mps[2]);
  const Vec3 acc_ecef = r_ecef_ned * Vec3(own.accel_ned_mps2[0], own.accel_ned_mps2[1], own.accel_ned_mps2[2]);

  out = EntityState{};
  out.header.version = cfg_.version;
  out.header.exercise = cfg_.exercise;
  out.header.timestamp = timestamp_from_ns(own.t_sample_ns, false);
  out.id = cfg_.id;
  out.force_id = cfg_.force_id;
  out.type = cfg_.type;
  out.alt_type = cfg_.alt_type;
  out.location_m = {pos.x(), pos.y(), pos.z()};
  out.orientation = {static_cast<float>(dis.heading_rad), static_cast<float>(dis.pitch_rad),
                     static_cast<float>(dis.roll_rad)};
  out.dr.algorithm = cfg_.dr_algorithm;
  out.dr.ang_vel_rps = to_f(w_body);
  if (dr_body_axes(cfg_.dr_algorithm)) {
    // Body-axis models: velocity in body axes; acceleration as the rate of the body-axis
    // velocity seen in the body (a_b = R^T a - w x v_b).
    const Vec3 v_b = r_ecef_body.transpose() * vel_ecef;
    out.velocity_mps = to_f(v_b);
    out.dr.accel_mps2 = to_f(r_ecef_body.transpose() * acc_ecef - w_body.cross(v_b));
  } else {
    out.velocity_mps = to_f(vel_ecef);
    out.dr.accel_mps2 = to_f(acc_ecef);
  }
  out.marking.set(cfg_.marking);
  out.capabilities = cfg_.capabilities;
  uint32_t app = 0;
  if (cfg_.type.kind == 1 && cfg_.type.domain == 4) {  // subsurface platform layout
    app |= kAppearanceHatchClosed | kAppearancePowerPlantOn;
    if (own.surfaced && cfg_.lights_when_surfaced) app |= kAppearanceRunningLights;
  }
  if (frozen) app |= kAppearanceFrozen;
  app |= static_cast<uint32_t>(damage_ & 0x3u) << 3;  // general appearance bits 3-4: damage
  out.appearance = app;

  if (!have_sent_) {
    pos_err_m_ = ori_err_rad_ = 0;
    return SendReason::kFirst;
  }
  const double t = static_cast<double>(own.t_sample_ns - t_sent_ns_) * 1e-9;
  Vec3 p_dr;
  dynamics::Mat3 r_dr;
  dead_reckon(dr_, t, p_dr, r_dr);
  pos_err_m_ = (p_dr - pos).norm();
  // Compare with the attitude as it will be sent (float angles), like a receiver would.
  ori_err_rad_ =
      rotation_angle(r_dr, dynamics::r_ned_from_body({static_cast<double>(out.orientation.phi),
                                                      static_cast<double>(out.orientation.theta),
                                                      static_cast<double>(out.orientation.psi)}));
  if (app != appearance_sent_) return SendReason::kAppearance;
  if (pos_err_m_ > cfg_.position_threshold_m) return SendReason::kPosition;
  if (ori_err_rad_ > cfg_.orientation_threshold_rad) return SendReason::kOrientation;
  if (static_cast<double>(tick_time_ns - tick_sent_ns_) * 1e-9 >= cfg_.heartbeat_s - 1e-9) {
    return SendReason::kHeartbeat;
  }
  return SendReason::kNone;
}

void OwnEntity::sent(const EntityState& es, int64_t t_sample_ns, int64_t tick_time_ns, SendReason why) noexcept {
  ++sent_by_reason_[static_cast<size_t>(why)];
  dr_ = dr_state_from(es);
  t_sent_ns_ = t_sample_ns;
  tick_sent_ns_ = tick_time_ns;
  appearance_sent_ = es.appearance;
  have_sent_ = true;
}

void OwnEntity::hash_state(kernel::StateHasher& h) const noexcept {
  h.boolean(have_sent_);
  h.i64(t_sent_ns_);
  h.i64(tick_sent_ns_);
  h.u64(appearance_sent_);
  h.f64(dr_.p0_ecef_m.x());
  h.f64(dr_.p0_ecef_m.y());
  h.f64(dr_.p0_ecef_m.z());
  for (uint64_t n : sent_by_reason_) h.u64(n);
  h.u64(invalid_);
  h.u64(damage_);
}

}  // namespace keel::net::dis
