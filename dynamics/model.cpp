#include "dynamics/model.hpp"

#include <algorithm>
#include <cmath>

namespace keel::dynamics {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Runaway bounds: a state beyond these is treated like a non-finite one.
constexpr double kMaxSpeedMps = 500.0;
constexpr double kMaxRateRps = 50.0;

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Point mass m at r added to an inertia matrix I_g (signs included: off-diagonals -I_xy).
Mat3 point_inertia(double m, const Vec3& r) {
  return m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
}

double slew(double current, double target, double max_step) {
  const double d = target - current;
  if (d > max_step) return current + max_step;
  if (d < -max_step) return current - max_step;
  return target;
}

}  // namespace

EulerZyx euler_zyx(const Eigen::Quaterniond& qn) noexcept {
  const Eigen::Quaterniond q = qn.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  EulerZyx e;
  e.roll_rad = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  e.pitch_rad = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  double h = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  if (h < 0) h += 2.0 * kPi;
  if (h >= 2.0 * kPi) h -= 2.0 * kPi;
  e.heading_rad = h;
  return e;
}

Eigen::Quaterniond quat_from_euler(double roll_rad, double pitch_rad, double heading_rad) noexcept {
  return (Eigen::AngleAxisd(heading_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
      .normalized();
}

Model::Model(const VehicleParams& p) : p_(p), surf_(surfaces_of(p.c)) {
  const double rho2 = 0.5 * p_.rho_kgpm3;
  const double L = p_.length_m;
  l2_ = rho2 * L * L;
  l3_ = l2_ * L;
  l4_ = l3_ * L;
  l5_ = l4_ * L;
  wake_ = has_wake_terms(p_.c) && p_.wake_ct1 > 0.0;
  wake_d_ = wake_ ? std::sqrt(p_.wake_ct1 + 1.0) - 1.0 : 0.0;

  // Stations: trapezoidal weights over the (non-uniform) table.
  n_st_ = std::min(p_.stations.count, kMaxStations);
  for (size_t i = 0; i < n_st_; ++i) {
    const double xl = i > 0 ? p_.stations.x_m[i - 1] : p_.stations.x_m[i];
    const double xr = i + 1 < n_st_ ? p_.stations.x_m[i + 1] : p_.stations.x_m[i];
    st_x_[i] = p_.stations.x_m[i];
    st_w_[i] = 0.5 * std::fabs(xr - xl);
    st_hh_[i] = 0.5 * p_.stations.h_m[i];
    st_hb_[i] = 0.5 * p_.stations.b_m[i];
    st_area_[i] = kPi * st_hh_[i] * st_hb_[i];
    cf_y_[i] = rho2 * p_.c.C_dy * p_.stations.h_m[i] * st_w_[i];
    cf_z_[i] = rho2 * p_.c.C_dz * p_.stations.b_m[i] * st_w_[i];
    v_full_ += st_w_[i] * st_area_[i];
    x_full_ += st_w_[i] * st_area_[i] * st_x_[i];
    r_max_ = std::max({r_max_, st_hh_[i], st_hb_[i]});
  }
  if (n_st_ > 0) {
    x_min_ = std::min(st_x_[0], st_x_[n_st_ - 1]);
    x_max_ = std::max(st_x_[0], st_x_[n_st_ - 1]);
  }
  if (v_full_ > 0) x_full_ /= v_full_;

  // Added mass: M_A = -rho/2 L^(3 + [row is a moment] + [column is a rotation]) A.
  const Coefficients& c = p_.c;
  const double a[6][6] = {
      {c.X_u_dot, c.X_v_dot, c.X_w_dot, c.X_p_dot, c.X_q_dot, c.X_r_dot},
      {c.Y_u_dot, c.Y_v_dot, c.Y_w_dot, c.Y_p_dot, c.Y_q_dot, c.Y_r_dot},
      {c.Z_u_dot, c.Z_v_dot, c.Z_w_dot, c.Z_p_dot, c.Z_q_dot, c.Z_r_dot},
      {c.K_u_dot, c.K_v_dot, c.K_w_dot, c.K_p_dot, c.K_q_dot, c.K_r_dot},
      {c.M_u_dot, c.M_v_dot, c.M_w_dot, c.M_p_dot, c.M_q_dot, c.M_r_dot},
      {c.N_u_dot, c.N_v_dot, c.N_w_dot, c.N_p_dot, c.N_q_dot, c.N_r_dot},
  };
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double scale = (i >= 3 ? L : 1.0) * (j >= 3 ? L : 1.0) * l3_;
      m_added_(i, j) = -scale * a[i][j];
    }
  }

  // Dry properties: the appendix values are with the tanks flooded; take the tank water out.
  const double g = p_.g_mps2;
  const Vec3 r_g(p_.r_g_m[0], p_.r_g_m[1], p_.r_g_m[2]);
  Mat3 i_flooded;
  i_flooded << p_.ix, -p_.ixy, -p_.ixz, -p_.ixy, p_.iy, -p_.iyz, -p_.ixz, -p_.iyz, p_.iz;
  const Vec3 r_fwd(p_.tanks.fwd_x_m, 0.0, p_.tanks.z_m);
  const Vec3 r_aft(p_.tanks.aft_x_m, 0.0, p_.tanks.z_m);
  const double wf = p_.tanks.fwd_capacity_n, wa = p_.tanks.aft_capacity_n;
  dry_weight_n_ = p_.weight_n - wf - wa;
  dry_r_g_ = (p_.weight_n * r_g - wf * r_fwd - wa * r_aft) / dry_weight_n_;
  // Parallel-axis bookkeeping about the origin: I_origin(all) = I_origin(dry) + tank points.
  dry_inertia_ = i_flooded - point_inertia(wf / g, r_fwd) - point_inertia(wa / g, r_aft);
  set_tank_levels(1.0, 1.0);
}

void Model::set_tank_levels(double fwd, double aft) noexcept {
  if (fwd == fwd_level_ && aft == aft_level_) return;
  fwd_level_ = fwd;
  aft_level_ = aft;
  rebuild_mass();
}

void Model::rebuild_mass() noexcept {
  const double g = p_.g_mps2;
  const Vec3 r_fwd(p_.tanks.fwd_x_m, 0.0, p_.tanks.z_m);
  const Vec3 r_aft(p_.tanks.aft_x_m, 0.0, p_.tanks.z_m);
  const double wf = fwd_level_ * p_.tanks.fwd_capacity_n;
  const double wa = aft_level_ * p_.tanks.aft_capacity_n;
  weight_n_ = dry_weight_n_ + wf + wa;
  mass_kg_ = weight_n_ / g;
  r_g_ = (dry_weight_n_ * dry_r_g_ + wf * r_fwd + wa * r_aft) / weight_n_;
  inertia_ = dry_inertia_ + point_inertia(wf / g, r_fwd) + point_inertia(wa / g, r_aft);
  Mat6 rb;
  rb.topLeftCorner<3, 3>() = mass_kg_ * Mat3::Identity();
  rb.topRightCorner<3, 3>() = -mass_kg_ * skew(r_g_);
  rb.bottomLeftCorner<3, 3>() = mass_kg_ * skew(r_g_);
  rb.bottomRightCorner<3, 3>() = inertia_;
  m_ = rb + m_added_;
  m_inv_ = m_.inverse();
  ++rebuilds_;
}

Hydrostatics Model::hydrostatics(double depth_m, const Mat3& r) const noexcept {
  Hydrostatics hs;
  hs.r_b_m = Vec3(p_.r_b_m[0], p_.r_b_m[1], p_.r_b_m[2]);
  hs.buoyancy_n = p_.buoyancy_n;
  if (n_st_ < 2 || v_full_ <= 0) return hs;
  // Depth of a body point (x, y, z): depth + r20 x + r21 y + r22 z.
  const double r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  // Fast path: the shallowest point of the bounding cylinder is under water.
  const double shallowest =
      depth_m + std::min(r20 * x_min_, r20 * x_max_) - r_max_ * std::sqrt(r21 * r21 + r22 * r22);
  if (shallowest - eta_bound_ >= 0.0) return hs;

  double vol = 0, mx = 0, my = 0, mz = 0;
  for (size_t i = 0; i < n_st_; ++i) {
    const double area_full = st_area_[i];
    if (area_full <= 0.0 || st_w_[i] <= 0.0) continue;
    // Depth of the section centre below the local surface (eta up: the surface is z = -eta).
    const double d0 = depth_m + r20 * st_x_[i] + st_eta_[i];
    const double a = r21 * st_hb_[i];             // depth = d0 + a Y + c Z on the unit disc
    const double c = r22 * st_hh_[i];
    const double n = std::sqrt(a * a + c * c);
    double frac = 0.0, yc = 0.0, zc = 0.0;
    if (n <= 1e-12 * (st_hh_[i] + st_hb_[i])) {
      frac = d0 > 0.0 ? 1.0 : 0.0;  // section plane parallel to the surface
    } else {
      const double t = d0 / n;
      if (t >= 1.0) {
        frac = 1.0;
      } else if (t > -1.0) {
        const double s = std::sqrt(1.0 - t * t);
        const double unit_area = 0.5 * kPi + t * s + std::asin(t);
        frac = unit_area / kPi;
        // Centroid of the segment u > -t of the unit disc, along the deepening direction.
        const double uc = unit_area > 0.0 ? (2.0 / 3.0) * s * s * s / unit_area : 0.0;
        yc = st_hb_[i] * uc * a / n;
        zc = st_hh_[i] * uc * c / n;
      }
    }
    const double dv = st_w_[i] * area_full * frac;
    vol += dv;
    mx += dv * st_x_[i];
    my += dv * yc;
    mz += dv * zc;
  }
  hs.submerged_fraction = vol / v_full_;
  hs.buoyancy_n = p_.buoyancy_n * hs.submerged_fraction;
  if (vol > 0.0) {
    hs.r_b_m += Vec3(mx / vol - x_full_, my / vol, mz / vol);
  }
  return hs;
}

void Model::set_waves(const WaveField* waves) noexcept {
  waves_ = waves != nullptr && !waves->calm() ? waves : nullptr;
  st_eta_.fill(0.0);
  st_eta_t_.fill(0.0);
  eta_bound_ = 0.0;
}

void Model::sample_surface(const State& s, double t_s) noexcept {
  if (waves_ == nullptr) return;
  const Mat3 r = s.q_ned_body.normalized().toRotationMatrix();
  const double r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  const double shallowest = s.pos_ned_m.z() + std::min(r20 * x_min_, r20 * x_max_) -
                            r_max_ * std::sqrt(r21 * r21 + r22 * r22);
  if (shallowest - waves_->max_height_m() >= 5.0) {
    st_eta_.fill(0.0);
    st_eta_t_.fill(0.0);
    eta_bound_ = 0.0;
    return;
  }
  for (size_t i = 0; i < n_st_; ++i) {
    const double n = s.pos_ned_m.x() + r(0, 0) * st_x_[i];
    const double e = s.pos_ned_m.y() + r(1, 0) * st_x_[i];
    const WaveSample w = waves_->sample(n, e, t_s);
    st_eta_[i] = w.height_m;
    st_eta_t_[i] = w.dheight_dt_mps;
  }
  eta_bound_ = waves_->max_height_m();
}

double Model::freeboard_m(const State& s) const noexcept {
  const Mat3 r = s.q_ned_body.normalized().toRotationMatrix();
  const double r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  double best = -1e300;
  for (size_t i = 0; i < n_st_; ++i) {
    const double d0 = s.pos_ned_m.z() + r20 * st_x_[i] + st_eta_[i];
    const double a = r21 * st_hb_[i], c = r22 * st_hh_[i];
    best = std::max(best, std::sqrt(a * a + c * c) - d0);
  }
  return n_st_ ? best : -s.pos_ned_m.z();
}

Vec6 Model::surface_damping(const Vec6& nu, const Mat3& r, double depth_m) const noexcept {
  Vec6 f = Vec6::Zero();
  if (p_.surface_damping_ratio <= 0.0 || n_st_ < 2) return f;
  const double r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  const double shallowest =
      depth_m + std::min(r20 * x_min_, r20 * x_max_) - r_max_ * std::sqrt(r21 * r21 + r22 * r22);
  if (shallowest - eta_bound_ >= 0.0) return f;  // fully submerged: no free surface to radiate waves
  std::array<double, kMaxStations> k{};
  double k_sum = 0.0;
  for (size_t i = 0; i < n_st_; ++i) {
    const double d0 = depth_m + r20 * st_x_[i] + st_eta_[i];
    const double a = r21 * st_hb_[i], c = r22 * st_hh_[i];
    const double n = std::sqrt(a * a + c * c);
    if (n <= 1e-12 * (st_hh_[i] + st_hb_[i])) continue;
    const double t = d0 / n;
    if (t <= -1.0 || t >= 1.0) continue;  // this section is not cut by the surface
    // Waterline chord: 2 sqrt(1 - t^2) on the unit disc, scaled along the cut direction.
    const double chord = 2.0 * std::sqrt(1.0 - t * t) *
                         std::sqrt((st_hb_[i] * c / n) * (st_hb_[i] * c / n) + (st_hh_[i] * a / n) * (st_hh_[i] * a / n));
    k[i] = p_.rho_kgpm3 * p_.g_mps2 * chord * st_w_[i];
    k_sum += k[i];
  }
  if (k_sum <= 0.0) return f;
  const double omega_n = std::sqrt(k_sum / m_(2, 2));
  const Vec3 down(r20, r21, r22);
  const Vec3 v1 = nu.head<3>(), w1 = nu.tail<3>();
  for (size_t i = 0; i < n_st_; ++i) {
    if (k[i] <= 0.0) continue;
    const Vec3 ri(st_x_[i], 0.0, 0.0);
    // NED vertical velocity of the section centre relative to the surface (which moves at -eta_t).
    const double zdot = down.dot(v1 + w1.cross(ri)) + st_eta_t_[i];
    const Vec3 fb = (-2.0 * p_.surface_damping_ratio * k[i] / omega_n * zdot) * down;
    f.head<3>() += fb;
    f.tail<3>() += ri.cross(fb);
  }
  return f;
}

Vec6 Model::cross_flow(const Vec6& nu) const noexcept {
  const double v = nu[1], w = nu[2], q = nu[4], r = nu[5];
  double fy = 0, fz = 0, mm = 0, mn = 0;
  for (size_t i = 0; i < n_st_; ++i) {
    const double x = st_x_[i];
    const double vl = v + x * r;  // local cross flow (reference §2.4)
    const double wl = w - x * q;
    const double u2 = vl * vl + wl * wl;
    if (u2 <= 1e-12) continue;
    const double g = (cf_y_[i] * vl * vl + cf_z_[i] * wl * wl) / std::sqrt(u2);
    fy -= g * vl;
    fz -= g * wl;
    mm += g * wl * x;
    mn -= g * vl * x;
  }
  Vec6 f;
  f << 0.0, fy, fz, 0.0, mm, mn;
  return f;
}

ForceParts Model::parts_at(const Vec6& nu, const Mat3& rot, double depth_m,
                           const State& held) const noexcept {
  const Coefficients& c = p_.c;
  const double u = nu[0], v = nu[1], w = nu[2], p = nu[3], q = nu[4], r = nu[5];
  const double uau = u * std::fabs(u);
  // Control surfaces in Brutzman's variables (see the header for the conventions), each
  // only where the vehicle has that surface (a missing surface is 0 in every term).
  const double ds = surf_.stern_planes ? held.stern_planes_rad : 0.0;
  const double db = surf_.bow_planes ? -held.fairwater_planes_rad : 0.0;
  const double drs = surf_.stern_rudder ? -held.rudder_rad : 0.0;
  const double drb = surf_.bow_rudder ? held.rudder_rad : 0.0;
  // The combined-rudder terms X_ur_delta_rudder and X_uv_delta_rudder act through Brutzman's
  // single rudder delta_r (> 0 turns to port) wherever the vehicle has a rudder. (Brutzman
  // multiplies X_ur_delta_rudder by delta_rb + delta_rs, which is 0 with his split.)
  const double dr = surf_.stern_rudder || surf_.bow_rudder ? -held.rudder_rad : 0.0;
  // Single shaft on the centreline: n_port = n_stbd = rpm.
  const double np = held.rpm, ns = held.rpm;
  const double s = p_.speed_per_rpm_mps;
  const double thrust_per = l2_ * c.C_d0 * s * s * 0.5;

  ForceParts f;
  // Hull: the hydrodynamic coefficient terms of §2.3 other than the control surfaces, and
  // the resistance rho/2 L^2 C_d0 u|u|.
  Vec6& h = f.hull;
  h[0] = l4_ * (c.X_pp * p * p + c.X_qq * q * q + c.X_rr * r * r + c.X_pr * p * r) +
         l3_ * (c.X_wq * w * q + c.X_vp * v * p + c.X_vr * v * r) +
         l2_ * (c.X_vv * v * v + c.X_ww * w * w + c.X_uu * uau) - l2_ * c.C_d0 * uau;
  h[1] = l4_ * (c.Y_pq * p * q + c.Y_qr * q * r) +
         l3_ * (c.Y_up * u * p + c.Y_ur * u * r + c.Y_vq * v * q + c.Y_wp * w * p +
                c.Y_wr * w * r + c.Y_uq * u * q) +
         l2_ * (c.Y_uv * u * v + c.Y_vw * v * w + c.Y_uu * uau + c.Y_uw * u * w);
  h[2] = l4_ * (c.Z_pp * p * p + c.Z_pr * p * r + c.Z_rr * r * r) +
         l3_ * (c.Z_uq * u * q + c.Z_vp * v * p + c.Z_vr * v * r + c.Z_up * u * p) +
         l2_ * (c.Z_uw * u * w + c.Z_vv * v * v);
  h[3] = l5_ * (c.K_pq * p * q + c.K_qr * q * r + c.K_pp * p * std::fabs(p) + c.K_p * p) +
         l4_ * (c.K_up * std::fabs(u) * p + c.K_ur * u * r + c.K_vq * v * q + c.K_wp * w * p +
                c.K_wr * w * r + c.K_uq * u * q) +
         l3_ * (c.K_uv * u * v + c.K_vw * v * w + c.K_uu * uau + c.K_uw * u * w);
  h[4] = l5_ * (c.M_pp * p * p + c.M_pr * p * r + c.M_rr * r * r + c.M_q * q +
                c.M_qq * q * std::fabs(q)) +
         l4_ * (c.M_uq * u * q + c.M_vp * v * p + c.M_vr * v * r) +
         l3_ * (c.M_uw * u * w + c.M_vv * v * v + c.M_uu * uau);
  h[5] = l5_ * (c.N_pq * p * q + c.N_qr * q * r + c.N_r * r + c.N_rr * r * std::fabs(r)) +
         l4_ * (c.N_up * u * p + c.N_ur * u * r + c.N_vq * v * q + c.N_wp * w * p +
                c.N_wr * w * r + c.N_uq * u * q) +
         l3_ * (c.N_uv * u * v + c.N_vw * v * w + c.N_uu * uau + c.N_uw * u * w);

  // Control surfaces.
  Vec6& k = f.control;
  k[0] = l3_ * (u * q * (c.X_uq_delta_bow * db + c.X_uq_delta_stern * ds) + u * r * c.X_ur_delta_rudder * dr) +
         l2_ * (u * v * c.X_uv_delta_rudder * dr + u * w * (c.X_uw_delta_bow * db + c.X_uw_delta_stern * ds) +
                uau * (c.X_uu_delta_b_delta_b * db * db + c.X_uu_delta_s_delta_s * ds * ds +
                       c.X_uu_delta_r_delta_r * (drb * drb + drs * drs)));
  k[1] = l2_ * uau * (c.Y_uu_delta_rb * drb + c.Y_uu_delta_rs * drs);
  k[2] = l2_ * uau * (c.Z_uu_delta_b * db + c.Z_uu_delta_s * ds);
  k[3] = l3_ * (-0.5 * uau * c.K_uu_planes * (db + ds));
  k[4] = l3_ * uau * (c.M_uu_delta_bow * db + c.M_uu_delta_stern * ds);
  k[5] = l3_ * (uau * c.N_uu_delta_rb * drb - uau * c.N_uu_delta_rs * drs);
  // Propeller-wake terms (Healey & Lienard, reference §2.5; with the control terms, as in
  // MSS's tau_control), each times epsilon(n), only for a set that has them (no shipped
  // vehicle: Brutzman's epsilon = 0, and the forces are then exactly as without them).
  // eu = epsilon u (wake_epsilon_u); Healey's u^2 is u|u| here, as in the other control
  // terms (the same for u > 0).
  if (wake_) {
    const double eu = wake_epsilon_u(u, held.rpm);
    const double eau = eu * std::fabs(u);  // epsilon u|u|
    k[0] += l3_ * c.X_qdsn * eu * q * ds + l2_ * (c.X_wdsn * eu * w * ds + c.X_dsdsn * eau * ds * ds);
    k[2] += l3_ * c.Z_qn * eu * q + l2_ * (c.Z_wn * eu * w + c.Z_dsn * eau * ds);
    k[3] += l4_ * c.K_pn * eu * p;
    k[4] += l4_ * c.M_qn * eu * q + l3_ * (c.M_wn * eu * w + c.M_dsn * eau * ds);
  }

  // Propulsion: the thrust of the shaft, and the yaw of differential rpm (none on the
  // centreline).
  f.propulsion[0] = thrust_per * (np * std::fabs(np) + ns * std::fabs(ns));
  f.propulsion[5] = -thrust_per * (np * std::fabs(np) * p_.y_port_propeller_m +
                                   ns * std::fabs(ns) * p_.y_stbd_propeller_m);

  // Rigid-body Coriolis and centripetal terms (the m[...] and inertia products of §2.3,
  // written as -[m w x v + m w x (w x r_G); m r_G x (w x v) + w x (I w)]).
  const Vec3 v1(u, v, w), w1(p, q, r);
  const Vec3 wxv = w1.cross(v1);
  f.rigid_body.head<3>() = -mass_kg_ * (wxv + w1.cross(w1.cross(r_g_)));
  f.rigid_body.tail<3>() = -(mass_kg_ * r_g_.cross(wxv) + w1.cross(inertia_ * w1));

  // Cross flow, and wave-radiation damping at the surface.
  f.cross_flow = cross_flow(nu);
  f.surface = surface_damping(nu, rot, depth_m);

  // Restoring: weight at r_G, buoyancy B' at r_B' (from the submerged stations).
  const Hydrostatics hs = hydrostatics(depth_m, rot);
  const Vec3 down(rot(2, 0), rot(2, 1), rot(2, 2));  // NED z axis in body coordinates
  f.restoring.head<3>() = (weight_n_ - hs.buoyancy_n) * down;
  f.restoring.tail<3>() = r_g_.cross(weight_n_ * down) - hs.r_b_m.cross(hs.buoyancy_n * down);
  return f;
}

double Model::wake_epsilon_u(double u, double rpm) const noexcept {
  if (!wake_) return 0.0;
  const double ct1 = p_.wake_ct1;
  const double sn = p_.speed_per_rpm_mps * rpm;  // the speed this shaft speed drives the boat at
  const double sgn_n = rpm > 0.0 ? 1.0 : (rpm < 0.0 ? -1.0 : 0.0);
  const double sgn_u = u < 0.0 ? -1.0 : 1.0;  // 1/sgn(u) = sgn(u)
  if (u != 0.0 && std::fabs(sn) <= 1e3 * std::fabs(u)) {
    const double eta = sn / u;
    const double ct = ct1 * eta * std::fabs(eta);
    const double eps = -1.0 + sgn_n * sgn_u * (std::sqrt(std::max(0.0, ct + 1.0)) - 1.0) / wake_d_;
    return eps * u;
  }
  // |u| sqrt(C_t + 1) = sqrt(u^2 + u^2 C_t), u^2 C_t = sgn(u) C_t1 (s n)|s n|.
  const double r = u * u + sgn_u * ct1 * sn * std::fabs(sn);
  return -u + sgn_n * (std::sqrt(std::max(0.0, r)) - std::fabs(u)) / wake_d_;
}

ForceParts Model::force_parts(const State& s) const noexcept {
  const Mat3 rot = s.q_ned_body.normalized().toRotationMatrix();
  return parts_at(s.nu, rot, s.pos_ned_m.z(), s);
}

Model::VecX Model::derivative(const VecX& x, const State& held) const noexcept {
  Eigen::Quaterniond q(x[3], x[4], x[5], x[6]);
  q.normalize();
  const Mat3 rot = q.toRotationMatrix();
  const Vec6 nu = x.segment<6>(7);
  VecX dx;
  dx.head<3>() = rot * nu.head<3>();
  // q_dot = 1/2 q (x) (0, omega)
  const Eigen::Quaterniond omega(0.0, nu[3], nu[4], nu[5]);
  const Eigen::Quaterniond qd = q * omega;
  dx[3] = 0.5 * qd.w();
  dx[4] = 0.5 * qd.x();
  dx[5] = 0.5 * qd.y();
  dx[6] = 0.5 * qd.z();
  // Control surfaces: a first-order lag behind the servo command (held over the tick);
  // without a lag the surface is held where the servo put it.
  const Actuators& a = p_.actuators;
  State fins = held;
  fins.rudder_rad = x[13];
  fins.stern_planes_rad = x[14];
  fins.fairwater_planes_rad = x[15];
  dx[13] = a.rudder_time_constant_s > 0 ? (held.rudder_servo_rad - x[13]) / a.rudder_time_constant_s : 0.0;
  dx[14] = a.stern_planes_time_constant_s > 0
               ? (held.stern_planes_servo_rad - x[14]) / a.stern_planes_time_constant_s
               : 0.0;
  dx[15] = a.fairwater_planes_time_constant_s > 0
               ? (held.fairwater_planes_servo_rad - x[15]) / a.fairwater_planes_time_constant_s
               : 0.0;
  dx.segment<6>(7) = m_inv_ * parts_at(nu, rot, x[2], fins).total();
  return dx;
}

void Model::rk4_step(State& s, double h) const noexcept {
  VecX x;
  x.head<3>() = s.pos_ned_m;
  x[3] = s.q_ned_body.w();
  x[4] = s.q_ned_body.x();
  x[5] = s.q_ned_body.y();
  x[6] = s.q_ned_body.z();
  x.segment<6>(7) = s.nu;
  x[13] = s.rudder_rad;
  x[14] = s.stern_planes_rad;
  x[15] = s.fairwater_planes_rad;
  const VecX k1 = derivative(x, s);
  const VecX k2 = derivative(x + 0.5 * h * k1, s);
  const VecX k3 = derivative(x + 0.5 * h * k2, s);
  const VecX k4 = derivative(x + h * k3, s);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  s.pos_ned_m = x.head<3>();
  s.q_ned_body = Eigen::Quaterniond(x[3], x[4], x[5], x[6]).normalized();
  s.nu = x.segment<6>(7);
  s.rudder_rad = x[13];
  s.stern_planes_rad = x[14];
  s.fairwater_planes_rad = x[15];
}

int Model::substeps(double dt_s) const noexcept {
  const double m = p_.max_step_s > 0 ? p_.max_step_s : dt_s;
  const double n = std::ceil(dt_s / m - 1e-9);
  return n < 1.0 ? 1 : (n > 1000.0 ? 1000 : static_cast<int>(n));
}

void Model::actuate(State& s, const Orders& o, double dt_s) const noexcept {
  const Actuators& a = p_.actuators;
  // The servo command slews toward the clamped order; the surface is the servo command
  // itself (no lag) or follows it with a first-order lag inside advance()'s sub-steps.
  auto move = [dt_s](double& pos, double& servo, double ord, double limit, double rate, double tau) {
    const double cur = tau > 0 ? servo : pos;
    const double target = std::isfinite(ord) ? std::clamp(ord, -limit, limit) : cur;
    servo = std::clamp(slew(cur, target, rate * dt_s), -limit, limit);
    if (tau > 0) {
      pos = std::clamp(pos, -limit, limit);
    } else {
      pos = servo;
    }
  };
  move(s.rudder_rad, s.rudder_servo_rad, o.rudder_rad, a.rudder_limit_rad, a.rudder_rate_rps,
       a.rudder_time_constant_s);
  move(s.stern_planes_rad, s.stern_planes_servo_rad, o.stern_planes_rad, a.stern_planes_limit_rad,
       a.stern_planes_rate_rps, a.stern_planes_time_constant_s);
  move(s.fairwater_planes_rad, s.fairwater_planes_servo_rad, o.fairwater_planes_rad,
       a.fairwater_planes_limit_rad, a.fairwater_planes_rate_rps, a.fairwater_planes_time_constant_s);
  const double ord = std::isfinite(o.rpm) ? std::clamp(o.rpm, -p_.max_rpm, p_.max_rpm) : s.rpm;
  if (a.shaft_time_constant_s > 0) {
    s.rpm += (ord - s.rpm) * (1.0 - std::exp(-dt_s / a.shaft_time_constant_s));
  } else {
    s.rpm = ord;
  }
  s.rpm = std::clamp(s.rpm, -p_.max_rpm, p_.max_rpm);
}

bool Model::update_tanks(State& s, const Orders& o, double dt_s) const noexcept {
  const Tanks& t = p_.tanks;
  const double depth = std::max(0.0, s.pos_ned_m.z() + t.z_m);
  const double blow_rate =
      t.blow_rate_surface_per_s * t.atmosphere_pa / (t.atmosphere_pa + p_.rho_kgpm3 * p_.g_mps2 * depth);
  auto level = [&](double l, bool vent) {
    if (vent) return std::min(1.0, l + t.flood_rate_per_s * dt_s);  // air escapes, sea enters
    if (o.blow) return std::max(0.0, l - blow_rate * dt_s);
    return l;
  };
  const double f = level(s.mbt_fwd_level, o.vent_fwd);
  const double a = level(s.mbt_aft_level, o.vent_aft);
  const bool changed = f != s.mbt_fwd_level || a != s.mbt_aft_level;
  s.mbt_fwd_level = f;
  s.mbt_aft_level = a;
  return changed;
}

StepStatus Model::advance(State& s, double dt_s) noexcept {
  const State before = s;
  set_tank_levels(s.mbt_fwd_level, s.mbt_aft_level);
  const int n = substeps(dt_s);
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) rk4_step(s, h);
  bool ok = s.pos_ned_m.allFinite() && s.nu.allFinite() && s.q_ned_body.coeffs().allFinite() &&
            std::isfinite(s.mbt_fwd_level) && std::isfinite(s.mbt_aft_level);
  ok = ok && s.nu.head<3>().norm() < kMaxSpeedMps && s.nu.tail<3>().norm() < kMaxRateRps;
  if (ok) return StepStatus::kOk;
  s = before;
  if (!s.pos_ned_m.allFinite()) s.pos_ned_m.setZero();
  if (!s.q_ned_body.coeffs().allFinite()) s.q_ned_body.setIdentity();
  s.nu.setZero();
  return StepStatus::kNonFinite;
}

}  // namespace keel::dynamics
