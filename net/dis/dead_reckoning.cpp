// DIS dead reckoning (see dead_reckoning.hpp).
#include "net/dis/dead_reckoning.hpp"

#include <algorithm>
#include <cmath>

namespace keel::net::dis {

namespace {

Mat3 skew(const Vec3& w) noexcept {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

// Coefficients of I, W, W^2 for exp(W t), R1 and R2 (W = skew(w), |w| = n, b = n t).
struct DrCoeffs {
  double e1, e2;      // exp(Wt) = I + e1 W + e2 W^2
  double r1_1, r1_2;  // R1 = t I + r1_1 W + r1_2 W^2
  double r2_1, r2_2;  // R2 = t^2/2 I + r2_1 W + r2_2 W^2
};

DrCoeffs coeffs(double n, double t) noexcept {
  const double b = n * t;
  DrCoeffs c{};
  if (b < 1e-2) {  // Taylor series; truncation error ~b^6 relative
    const double b2 = b * b, b4 = b2 * b2;
    const double t2 = t * t, t3 = t2 * t, t4 = t3 * t;
    c.e1 = t * (1 - b2 / 6 + b4 / 120);
    c.e2 = t2 * (0.5 - b2 / 24 + b4 / 720);
    c.r1_1 = c.e2;
    c.r1_2 = t3 * (1.0 / 6 - b2 / 120 + b4 / 5040);
    c.r2_1 = t3 * (1.0 / 3 - b2 / 30 + b4 / 840);
    c.r2_2 = t4 * (1.0 / 8 - b2 / 144 + b4 / 5760);
    return c;
  }
  const double s = std::sin(b), co = std::cos(b);
  const double n2 = n * n, n3 = n2 * n;
  c.e1 = s / n;
  c.e2 = (1 - co) / n2;
  c.r1_1 = c.e2;
  c.r1_2 = (b - s) / n3;
  c.r2_1 = (s - b * co) / n3;
  c.r2_2 = (0.5 * t * t - (co + b * s - 1) / n2) / n2;
  return c;
}

}  // namespace

bool dr_rotates(uint8_t a) noexcept { return a == 3 || a == 4 || a == 7 || a == 8; }
bool dr_body_axes(uint8_t a) noexcept { return a >= 6 && a <= 9; }

DrState dr_state_from(const EntityState& es) noexcept {
  DrState s;
  s.algorithm = es.dr.algorithm;
  s.p0_ecef_m = {es.location_m.x, es.location_m.y, es.location_m.z};
  s.v0_mps = {static_cast<double>(es.velocity_mps.x), static_cast<double>(es.velocity_mps.y),
              static_cast<double>(es.velocity_mps.z)};
  s.a0_mps2 = {static_cast<double>(es.dr.accel_mps2.x), static_cast<double>(es.dr.accel_mps2.y),
               static_cast<double>(es.dr.accel_mps2.z)};
  s.w_body_rps = {static_cast<double>(es.dr.ang_vel_rps.x),
                  static_cast<double>(es.dr.ang_vel_rps.y),
                  static_cast<double>(es.dr.ang_vel_rps.z)};
  s.r0_ecef_from_body = dynamics::r_ned_from_body({static_cast<double>(es.orientation.phi),
                                                   static_cast<double>(es.orientation.theta),
                                                   static_cast<double>(es.orientation.psi)});
  return s;
}

Mat3 body_rotation(const Vec3& w, double t) noexcept {
  const DrCoeffs c = coeffs(w.norm(), t);
  const Mat3 om = skew(w);
  return Mat3::Identity() + c.e1 * om + c.e2 * (om * om);
}

Vec3 dead_reckon_position(const DrState& s, double t) noexcept {
  switch (s.algorithm) {
    case 2:
    case 3: return s.p0_ecef_m + s.v0_mps * t;
    case 4:
    case 5: return s.p0_ecef_m + s.v0_mps * t + 0.5 * t * t * s.a0_mps2;
    case 6:
    case 7:
    case 8:
    case 9: {
      const Vec3& w = s.w_body_rps;
      const DrCoeffs c = coeffs(w.norm(), t);
      // R1 v = t v + r1_1 (w x v) + r1_2 w x (w x v); likewise R2 a.
      const Vec3 wv = w.cross(s.v0_mps);
      Vec3 body = t * s.v0_mps + c.r1_1 * wv + c.r1_2 * w.cross(wv);
      if (s.algorithm == 8 || s.algorithm == 9) {
        const Vec3 wa = w.cross(s.a0_mps2);
        body += 0.5 * t * t * s.a0_mps2 + c.r2_1 * wa + c.r2_2 * w.cross(wa);
      }
      return s.p0_ecef_m + s.r0_ecef_from_body * body;
    }
    default: return s.p0_ecef_m;  // 0 (other), 1 (static), unknown
  }
}

void dead_reckon(const DrState& s, double t, Vec3& pos, Mat3& r) noexcept {
  pos = dead_reckon_position(s, t);
  r = dr_rotates(s.algorithm) ? Mat3(s.r0_ecef_from_body * body_rotation(s.w_body_rps, t)) : s.r0_ecef_from_body;
}

DrCache make_cache(const DrState& s) noexcept {
  DrCache c;
  const Vec3& w = s.w_body_rps;
  c.w_norm = w.norm();
  const Mat3 om = skew(w);
  c.r0_w = s.r0_ecef_from_body * om;
  c.r0_w2 = c.r0_w * om;
  c.v = s.v0_mps;
  c.a = s.a0_mps2;
  const Vec3 wv = w.cross(s.v0_mps), wa = w.cross(s.a0_mps2);
  c.r0v = s.r0_ecef_from_body * s.v0_mps;
  c.r0wv = s.r0_ecef_from_body * wv;
  c.r0wwv = s.r0_ecef_from_body * w.cross(wv);
  c.r0a = s.r0_ecef_from_body * s.a0_mps2;
  c.r0wa = s.r0_ecef_from_body * wa;
  c.r0wwa = s.r0_ecef_from_body * w.cross(wa);
  return c;
}

namespace {
Vec3 position_from(const DrState& s, const DrCache& c, const DrCoeffs& k, double t) noexcept {
  Vec3 pos;
  switch (s.algorithm) {
    case 2:
    case 3: pos = s.p0_ecef_m + t * c.v; break;
    case 4:
    case 5: pos = s.p0_ecef_m + t * c.v + (0.5 * t * t) * c.a; break;
    case 6:
    case 7: pos = s.p0_ecef_m + t * c.r0v + k.r1_1 * c.r0wv + k.r1_2 * c.r0wwv; break;
    case 8:
    case 9:
      pos = s.p0_ecef_m + t * c.r0v + k.r1_1 * c.r0wv + k.r1_2 * c.r0wwv + (0.5 * t * t) * c.r0a + k.r2_1 * c.r0wa +
            k.r2_2 * c.r0wwa;
      break;
    default: pos = s.p0_ecef_m; break;
  }
  return pos;
}
}  // namespace

Vec3 dead_reckon_position(const DrState& s, const DrCache& c, double t) noexcept {
  DrCoeffs k{};
  if (dr_body_axes(s.algorithm)) k = coeffs(c.w_norm, t);
  return position_from(s, c, k, t);
}

void dead_reckon(const DrState& s, const DrCache& c, double t, Vec3& pos, Mat3& r) noexcept {
  const bool rot = dr_rotates(s.algorithm), body = dr_body_axes(s.algorithm);
  DrCoeffs k{};
  if (rot || body) k = coeffs(c.w_norm, t);
  pos = position_from(s, c, k, t);
  r = rot ? Mat3(s.r0_ecef_from_body + k.e1 * c.r0_w + k.e2 * c.r0_w2) : s.r0_ecef_from_body;
}

Mat3 dead_reckon_orientation(uint8_t algorithm, const Mat3& r0, const Mat3& r0_w, const Mat3& r0_w2, double w_norm,
                             double t) noexcept {
  if (!dr_rotates(algorithm)) return r0;
  const DrCoeffs k = coeffs(w_norm, t);
  return r0 + k.e1 * r0_w + k.e2 * r0_w2;
}

double rotation_angle(const Mat3& a, const Mat3& b) noexcept {
  const double c = 0.5 * ((a.transpose() * b).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace keel::net::dis
