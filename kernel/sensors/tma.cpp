#include "kernel/sensors/tma.hpp"

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

#include "kernel/sensors/periscope.hpp"  // wrap_pi, wrap_2pi

namespace keel::kernel::sensors {

namespace {
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

struct Row {
  double tau, b, sb, cb, w_b, on, oe, r, w_r;
  bool has_range;
};

double tau_of(const Observation& o, int64_t t_ref) { return static_cast<double>(o.t_ns - t_ref) * 1e-9; }

// The observations a solve uses: every one with a range, and the bearings on an even stride
// that ends at the newest, at most about kTmaMaxBearings of them (bounded cost).
struct Selection {
  size_t n = 0, stride = 1;
  [[nodiscard]] bool use(const Tracker& tr, size_t i) const noexcept {
    return (n - 1 - i) % stride == 0 || tr.oldest(i).has_range();
  }
};
Selection select(const Tracker& tr) noexcept {
  Selection s;
  s.n = tr.kept();
  s.stride = (s.n + kTmaMaxBearings - 1) / kTmaMaxBearings;
  if (s.stride == 0) s.stride = 1;
  return s;
}

// Cost and normal equations of the true residuals at x.
double normal_equations(const Tracker& tr, int64_t t_ref, const Vec4& x, Mat4& jtj, Vec4& jtr, double* bearing_ss,
                        size_t* n_b) {
  jtj.setZero();
  jtr.setZero();
  double cost = 0, ss = 0;
  size_t nb = 0;
  const Selection sel = select(tr);
  for (size_t i = 0; i < sel.n; ++i) {
    if (!sel.use(tr, i)) continue;
    const Observation& o = tr.oldest(i);
    const double tau = tau_of(o, t_ref);
    const double dn = x(0) + x(2) * tau - o.own_north_m;
    const double de = x(1) + x(3) * tau - o.own_east_m;
    const double r2 = std::max(dn * dn + de * de, 1.0);
    const double r = std::sqrt(r2);
    // Bearing residual.
    const double wb = 1.0 / (o.bearing_sigma_rad * o.bearing_sigma_rad);
    const double res = wrap_pi(o.bearing_rad - std::atan2(de, dn));
    Vec4 j;
    j << -de / r2, dn / r2, -de / r2 * tau, dn / r2 * tau;
    jtj.noalias() += wb * j * j.transpose();
    jtr.noalias() += wb * res * j;
    cost += wb * res * res;
    ss += res * res;
    ++nb;
    if (o.has_range()) {
      const double wr = 1.0 / (o.range_sigma_m * o.range_sigma_m);
      const double rr = o.range_m - r;
      Vec4 k;
      k << dn / r, de / r, dn / r * tau, de / r * tau;
      jtj.noalias() += wr * k * k.transpose();
      jtr.noalias() += wr * rr * k;
      cost += wr * rr * rr;
    }
  }
  if (bearing_ss) *bearing_ss = ss;
  if (n_b) *n_b = nb;
  return cost;
}

double cost_at(const Tracker& tr, int64_t t_ref, const Vec4& x) {
  Mat4 a;
  Vec4 b;
  return normal_equations(tr, t_ref, x, a, b, nullptr, nullptr);
}

// Pseudo-linear pass; `range_guess` (per-observation weights) from x_prev when given.
bool pseudo_linear(const Tracker& tr, int64_t t_ref, const Vec4* x_prev, Vec4& x) {
  Mat4 a = Mat4::Zero();
  Vec4 y = Vec4::Zero();
  const Selection sel = select(tr);
  for (size_t i = 0; i < sel.n; ++i) {
    if (!sel.use(tr, i)) continue;
    const Observation& o = tr.oldest(i);
    const double tau = tau_of(o, t_ref);
    const double sb = std::sin(o.bearing_rad), cb = std::cos(o.bearing_rad);
    double r2 = 1.0;
    if (x_prev != nullptr) {
      const double dn = (*x_prev)(0) + (*x_prev)(2) * tau - o.own_north_m;
      const double de = (*x_prev)(1) + (*x_prev)(3) * tau - o.own_east_m;
      r2 = std::max(dn * dn + de * de, 1.0);
    }
    const double wb = 1.0 / (o.bearing_sigma_rad * o.bearing_sigma_rad * r2);
    Vec4 h;
    h << -sb, cb, -sb * tau, cb * tau;
    a.noalias() += wb * h * h.transpose();
    y.noalias() += wb * (-sb * o.own_north_m + cb * o.own_east_m) * h;
    if (o.has_range()) {
      const double wr = 1.0 / (o.range_sigma_m * o.range_sigma_m);
      Vec4 g;
      g << cb, sb, cb * tau, sb * tau;
      a.noalias() += wr * g * g.transpose();
      y.noalias() += wr * (o.range_m + cb * o.own_north_m + sb * o.own_east_m) * g;
    }
  }
  // Scale-aware regularisation: a tiny ridge keeps a singular (unmanoeuvred) system finite.
  const double tr_a = a.trace();
  if (!(tr_a > 0) || !std::isfinite(tr_a)) return false;
  a += Mat4::Identity() * (tr_a * 1e-12);
  Eigen::FullPivLU<Mat4> lu(a);
  x = lu.solve(y);
  return x.allFinite();
}
}  // namespace

TmaSolution solve_tma(const Tracker& tr, const TmaConfig& cfg, int64_t t_ns, double own_north_m,
                      double own_east_m) noexcept {
  TmaSolution s;
  s.tracker = tr.number;
  s.contact = tr.contact;
  s.t_ns = t_ns;
  const size_t n = tr.kept();
  s.observations = static_cast<uint32_t>(n);
  if (n < 2) return s;
  const int64_t t_ref = tr.oldest(n - 1).t_ns;
  s.span_s = static_cast<double>(t_ref - tr.oldest(0).t_ns) * 1e-9;
  if (n < cfg.min_observations || s.span_s < cfg.min_span_s) return s;

  Vec4 x;
  if (!pseudo_linear(tr, t_ref, nullptr, x)) return s;
  Vec4 x2;
  if (pseudo_linear(tr, t_ref, &x, x2)) x = x2;
  // The pseudo-linear estimate collapses onto the own ship when the range is not observable
  // (no manoeuvre yet): start instead from a stationary target on the newest bearing, at the
  // newest stadimeter range if there is one, else at kTmaDefaultRange_m.
  const Observation& newest = tr.oldest(n - 1);
  auto range_of = [&](const Vec4& v) {
    return std::hypot(v(0) - newest.own_north_m, v(1) - newest.own_east_m);
  };
  if (range_of(x) < kTmaMinRange_m || std::hypot(x(2), x(3)) > kTmaMaxSpeed_mps) {
    double r0 = kTmaDefaultRange_m;
    for (size_t i = n; i-- > 0;) {
      if (tr.oldest(i).has_range()) {
        r0 = tr.oldest(i).range_m;
        break;
      }
    }
    x << newest.own_north_m + r0 * std::cos(newest.bearing_rad), newest.own_east_m + r0 * std::sin(newest.bearing_rad),
        0.0, 0.0;
  }

  // Gauss-Newton with step halving.
  Mat4 jtj;
  Vec4 jtr;
  double ss = 0;
  size_t nb = 0;
  double cost = normal_equations(tr, t_ref, x, jtj, jtr, &ss, &nb);
  for (int it = 0; it < kTmaMaxIterations; ++it) {
    const double tr_j = jtj.trace();
    if (!(tr_j > 0) || !std::isfinite(tr_j)) break;
    Eigen::FullPivLU<Mat4> lu(jtj + Mat4::Identity() * (tr_j * 1e-12));
    const Vec4 dx = lu.solve(jtr);
    if (!dx.allFinite()) break;
    double step = 1.0;
    bool improved = false;
    for (int h = 0; h < 4; ++h) {
      const Vec4 xn = x + step * dx;
      const double c = cost_at(tr, t_ref, xn);
      if (c < cost) {
        x = xn;
        improved = true;
        break;
      }
      step *= 0.5;
    }
    if (!improved) break;
    const double prev = cost;
    cost = normal_equations(tr, t_ref, x, jtj, jtr, &ss, &nb);
    if (prev - cost < 1e-9 * prev) break;
  }
  if (!x.allFinite()) return s;

  // Covariance and the solution at t_ns.
  const double tr_j = jtj.trace();
  Eigen::FullPivLU<Mat4> lu(jtj + Mat4::Identity() * (tr_j * 1e-12));
  const Mat4 p = lu.inverse();
  const double dt = static_cast<double>(t_ns - t_ref) * 1e-9;
  s.north_m = x(0) + x(2) * dt;
  s.east_m = x(1) + x(3) * dt;
  s.vel_north_mps = x(2);
  s.vel_east_mps = x(3);
  const double dn = s.north_m - own_north_m, de = s.east_m - own_east_m;
  s.range_m = std::hypot(dn, de);
  s.bearing_rad = wrap_2pi(std::atan2(de, dn));
  s.speed_mps = std::hypot(x(2), x(3));
  s.course_rad = wrap_2pi(std::atan2(x(3), x(2)));
  const double r = std::max(s.range_m, 1.0);
  Vec4 g_r;
  g_r << dn / r, de / r, dn / r * dt, de / r * dt;
  const double v = std::max(s.speed_mps, 1e-3);
  Vec4 g_v;
  g_v << 0, 0, x(2) / v, x(3) / v;
  Vec4 g_c;
  g_c << 0, 0, -x(3) / (v * v), x(2) / (v * v);
  s.range_sigma_m = std::sqrt(std::max(0.0, g_r.dot(p * g_r)));
  s.speed_sigma_mps = std::sqrt(std::max(0.0, g_v.dot(p * g_v)));
  s.course_sigma_rad = std::sqrt(std::max(0.0, g_c.dot(p * g_c)));
  s.rms_bearing_residual_rad = nb > 0 ? std::sqrt(ss / static_cast<double>(nb)) : 0;
  s.valid = std::isfinite(s.range_m) && std::isfinite(s.range_sigma_m) && range_of(x) >= kTmaMinRange_m &&
            s.speed_mps <= kTmaMaxSpeed_mps;
  s.converged = s.valid && s.range_sigma_m < 0.25 * s.range_m;
  return s;
}

}  // namespace keel::kernel::sensors
