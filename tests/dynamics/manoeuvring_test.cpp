// Manoeuvring fidelity (issue 14): symmetry of the hull terms, control surfaces acting
// only where the vehicle has them, the sign rules of the loader, actuator lags.
#include <bit>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tests/dynamics/sim.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include <CppUTest/TestHarness.h>

using namespace keel;
using namespace keel::test;

namespace {

const char* const kShipped[] = {"config/vehicles/ssn.toml", "config/vehicles/ssn-appendix-b.toml",
                                "config/vehicles/suboff.toml"};

bool symmetric(const dynamics::VehicleParams& p) {
  const auto& c = p.c;
  // Port-starboard symmetric: no lateral offsets, no lateral products of inertia, no term
  // of the wrong parity in v, p, r (those a mirror-symmetric hull cannot have).
  return p.r_g_m[1] == 0 && p.r_b_m[1] == 0 && p.ixy == 0 && p.iyz == 0 &&
         p.y_port_propeller_m == -p.y_stbd_propeller_m && c.Y_uq == 0 && c.Y_uu == 0 &&
         c.Y_uw == 0 && c.Z_up == 0 && c.K_uq == 0 && c.K_uu == 0 && c.K_uw == 0 &&
         c.K_uu_planes == 0 && c.N_uq == 0 && c.N_uu == 0 && c.N_uw == 0 && c.Y_w_dot == 0 &&
         c.Y_q_dot == 0 && c.Y_u_dot == 0 && c.K_u_dot == 0 && c.K_w_dot == 0 && c.K_q_dot == 0 &&
         c.N_u_dot == 0 && c.N_w_dot == 0 && c.N_q_dot == 0 && c.X_v_dot == 0 && c.X_p_dot == 0 &&
         c.X_r_dot == 0 && c.Z_v_dot == 0 && c.Z_p_dot == 0 && c.Z_r_dot == 0 && c.M_v_dot == 0 &&
         c.M_p_dot == 0 && c.M_r_dot == 0;
}

// A busy order sequence over 10 minutes: hard rudder both ways, planes, speed changes.
void orders_at(double t, const dynamics::VehicleParams& p, dynamics::Orders& o) {
  const double rpm = p.max_rpm;
  o.rpm = t < 200 ? 0.75 * rpm : (t < 400 ? 0.4 * rpm : rpm);
  o.rudder_rad = t < 90 ? 20 * kDeg : (t < 250 ? -30 * kDeg : (t < 420 ? 10 * kDeg : -5 * kDeg));
  o.stern_planes_rad = t < 120 ? 4 * kDeg : (t < 300 ? -6 * kDeg : 2 * kDeg);
  o.fairwater_planes_rad = t < 60 ? -3 * kDeg : (t < 500 ? 5 * kDeg : 0.0);
}

// Healey & Lienard's propeller-wake terms of the NPS AUV II (1993, as in MSS npsauv.m:
// X_qdsn ... M_dsn, C_t1 = 0.008 L^2/2 with L = 5.3 m), put on SUBOFF for the tests: no
// shipped vehicle has them.
dynamics::VehicleParams with_wake_terms(dynamics::VehicleParams p) {
  auto& c = p.c;
  c.X_qdsn = 2.0e-3;
  c.X_wdsn = 3.5e-3;
  c.X_dsdsn = -1.6e-3;
  c.Z_qn = -2.9e-3;
  c.Z_wn = -5.1e-3;
  c.Z_dsn = -1.0e-2;
  c.K_pn = -5.7e-4;
  c.M_qn = -1.6e-3;
  c.M_wn = -2.9e-3;
  c.M_dsn = -5.2e-3;
  p.wake_ct1 = 0.008 * 5.3 * 5.3 / 2.0;
  return p;
}

struct Worst {
  double diff = 0;
  const char* field = "";
  double t = 0;
  long inexact = 0;  // samples where a mirrored value was not bit-identical
};

void compare(Worst& w, const char* field, double expect, double got, double t) {
  const double d = std::fabs(expect - got);
  if (std::bit_cast<uint64_t>(expect) != std::bit_cast<uint64_t>(got) && !(expect == 0 && got == 0)) ++w.inexact;
  if (d > w.diff) {
    w.diff = d;
    w.field = field;
    w.t = t;
  }
}

}  // namespace

TEST_GROUP(ManoeuvringSymmetry){};

// Mirrored orders (rudder negated) must give the mirrored trajectory: y, v, p, r, roll and
// heading negated, everything else equal. A term odd in r in pitch or heave (Brutzman's
// M_rr r|r|) breaks this.
TEST(ManoeuvringSymmetry, MirroredOrdersGiveMirroredTrajectoriesForTenMinutes) {
  // The shipped vehicles, and SUBOFF with every hull term a symmetric hull may have set
  // (M_rr and Z_rr among them: the shipped sets have them 0).
  std::vector<std::pair<std::string, dynamics::VehicleParams>> cases;
  for (const char* path : kShipped) cases.emplace_back(path, vehicle(path));
  auto full = vehicle("config/vehicles/suboff.toml");
  auto& c = full.c;
  c.M_rr = 0.004;
  c.Z_rr = 0.003;
  c.X_vr = 0.02;
  c.X_vv = -0.03;
  c.X_rr = -0.002;
  c.Z_vv = -0.01;
  c.M_vv = 0.005;
  c.M_vr = 0.002;
  c.Z_vr = 0.003;
  c.X_ur_delta_rudder = 0.004;
  c.X_uv_delta_rudder = 0.003;
  cases.emplace_back("suboff.toml with M_rr, Z_rr, X_vr ... set", full);
  cases.emplace_back("suboff.toml with Healey's wake terms",
                     with_wake_terms(vehicle("config/vehicles/suboff.toml")));
  for (const auto& [name, p] : cases) {
    const char* path = name.c_str();
    CHECK_TEXT(symmetric(p), path);
    Sim a(p), b(p);
    for (Sim* s : {&a, &b}) {
      s->state.pos_ned_m = {0, 0, 120};
      s->state.nu[0] = 0.75 * p.max_rpm * p.speed_per_rpm_mps;
      s->state.rpm = 0.75 * p.max_rpm;
    }
    Worst w;
    double max_east = 0;
    const double dt = 0.1;
    for (int i = 0; i < 6000; ++i) {
      orders_at(a.t_s, p, a.orders);
      orders_at(b.t_s, p, b.orders);
      b.orders.rudder_rad = -b.orders.rudder_rad;
      a.tick(dt);
      b.tick(dt);
      const auto& x = a.state;
      const auto& y = b.state;
      compare(w, "north", x.pos_ned_m.x(), y.pos_ned_m.x(), a.t_s);
      compare(w, "east", -x.pos_ned_m.y(), y.pos_ned_m.y(), a.t_s);
      compare(w, "depth", x.pos_ned_m.z(), y.pos_ned_m.z(), a.t_s);
      compare(w, "q.w", x.q_ned_body.w(), y.q_ned_body.w(), a.t_s);
      compare(w, "q.x (roll)", -x.q_ned_body.x(), y.q_ned_body.x(), a.t_s);
      compare(w, "q.y (pitch)", x.q_ned_body.y(), y.q_ned_body.y(), a.t_s);
      compare(w, "q.z (heading)", -x.q_ned_body.z(), y.q_ned_body.z(), a.t_s);
      const char* nu[] = {"u", "v", "w", "p", "q", "r"};
      const double sign[] = {1, -1, 1, -1, 1, -1};
      for (int k = 0; k < 6; ++k) compare(w, nu[k], sign[k] * x.nu[k], y.nu[k], a.t_s);
      compare(w, "rudder", -x.rudder_rad, y.rudder_rad, a.t_s);
      max_east = std::max(max_east, std::fabs(x.pos_ned_m.y()));
    }
    CHECK_EQUAL(0, a.faults + b.faults);
    // The turns really happened (the test cannot pass on a boat that did not move).
    CHECK(max_east > 2.0 * p.length_m);
    std::printf("\n  %-40s worst mirror difference %.3g (%s at %.1f s), %ld inexact samples",
                path, w.diff, w.field, w.t, w.inexact);
    if (w.diff > 1e-9) std::printf("  <- over 1e-9\n");
    CHECK(w.diff <= 1e-9);
  }
}

// A boat turning at the same rate to port and to starboard pitches and sinks the same:
// with M_rr set (the term must be even in r), a port and a starboard turn agree.
TEST(ManoeuvringSymmetry, PitchMomentOfYawRateIsEvenInR) {
  auto p = vehicle("config/vehicles/suboff.toml");
  p.c.M_rr = 0.01;
  p.c.Z_rr = 0.01;
  dynamics::Model m(p);
  dynamics::State s;
  s.pos_ned_m = {0, 0, 50};
  s.nu << 2.0, 0, 0, 0, 0, 0.1;
  const auto fs = m.forces(s);
  s.nu[5] = -0.1;
  const auto fp = m.forces(s);
  DOUBLES_EQUAL(fs[2], fp[2], 0.0);
  DOUBLES_EQUAL(fs[4], fp[4], 0.0);
  DOUBLES_EQUAL(fs[5], -fp[5], 0.0);
  // ... and the term is there: r^2 contributes rho/2 L^5 M_rr r^2.
  auto q = p;
  q.c.M_rr = 0.0;
  dynamics::Model m0(q);
  const double l5 = 0.5 * p.rho_kgpm3 * std::pow(p.length_m, 5);
  DOUBLES_EQUAL(l5 * 0.01 * 0.01, fp[4] - m0.forces(s)[4], 1e-9 * std::fabs(fp[4]) + 1e-9);
}

TEST_GROUP(ManoeuvringSurfaces){};

// Surfaces are those whose force or moment coefficients are set.
TEST(ManoeuvringSurfaces, ShippedVehiclesHaveTheirSurfaces) {
  const auto ssn = dynamics::surfaces_of(vehicle("config/vehicles/ssn.toml").c);
  CHECK(!ssn.bow_rudder && ssn.stern_rudder && ssn.bow_planes && ssn.stern_planes);
  const auto sub = dynamics::surfaces_of(vehicle("config/vehicles/suboff.toml").c);
  CHECK(!sub.bow_rudder && sub.stern_rudder && !sub.bow_planes && sub.stern_planes);
}

// A vehicle with no bow rudder has none: a bow-rudder coefficient set on it changes
// nothing, and the rudder drag counts the one rudder it has.
TEST(ManoeuvringSurfaces, RudderTermsActOnlyThroughTheRuddersTheVehicleHas) {
  auto p = vehicle("config/vehicles/suboff.toml");
  dynamics::State s;
  s.pos_ned_m = {0, 0, 50};
  s.nu << 2.0, -0.1, 0, 0, 0, 0.05;
  s.rudder_rad = 0.3;
  const auto base = dynamics::Model(p).forces(s);
  // Rudder drag: one stern rudder, X = rho/2 L^2 u|u| X_uu_delta_r_delta_r delta^2.
  auto q = p;
  q.c.X_uu_delta_r_delta_r = 0.0;
  const double l2 = 0.5 * p.rho_kgpm3 * p.length_m * p.length_m;
  DOUBLES_EQUAL(l2 * 4.0 * p.c.X_uu_delta_r_delta_r * 0.09, base[0] - dynamics::Model(q).forces(s)[0],
                1e-9 * std::fabs(base[0]) + 1e-9);
  // X_ur_delta_rudder acts (through the stern rudder, Brutzman's delta_r = -rudder).
  q = p;
  q.c.X_ur_delta_rudder = 0.01;
  const double l3 = l2 * p.length_m;
  DOUBLES_EQUAL(l3 * 2.0 * 0.05 * 0.01 * -0.3, dynamics::Model(q).forces(s)[0] - base[0],
                1e-9 * std::fabs(base[0]) + 1e-9);
}

TEST(ManoeuvringSurfaces, RightRudderYawsTheBowToStarboardOnEveryShippedVehicle) {
  for (const char* path : kShipped) {
    Sim sim(vehicle(path));
    sim.state.pos_ned_m = {0, 0, 100};
    sim.state.nu[0] = 3.0;
    sim.state.rpm = 3.0 / sim.model.params().speed_per_rpm_mps;
    sim.orders.rpm = sim.state.rpm;
    sim.orders.rudder_rad = 15 * kDeg;
    sim.run(30, 10);
    CHECK_TEXT(sim.state.nu[5] > 0, path);
  }
}

TEST_GROUP(ManoeuvringActuators){};

// A 0.1 s fin lag at 20 Hz: the surface follows a step of its servo command as
// 1 - exp(-t / tau) inside the tick (RK4 over the sub-steps), not a tick late.
TEST(ManoeuvringActuators, FirstOrderFinLagIsIntegratedInsideTheTick) {
  auto p = vehicle("config/vehicles/suboff.toml");
  p.actuators.rudder_rate_rps = 1000.0;  // the servo steps: the lag alone shapes the response
  p.actuators.rudder_time_constant_s = 0.1;
  Sim sim(p);
  sim.state.pos_ned_m = {0, 0, 50};
  sim.orders.rudder_rad = 10 * kDeg;
  const double dt = 0.05;
  double worst = 0;
  for (int i = 1; i <= 10; ++i) {
    sim.tick(dt);
    const double expect = 10 * kDeg * (1.0 - std::exp(-i * dt / 0.1));
    worst = std::max(worst, std::fabs(sim.state.rudder_rad - expect));
    if (i == 1) {
      // After one tick (half a time constant) the rudder is at 39 %, not 0 % or 100 %.
      DOUBLES_EQUAL(10 * kDeg * (1.0 - std::exp(-0.5)), sim.state.rudder_rad, 1e-3 * kDeg);
    }
  }
  std::printf("\n  fin lag: worst difference from 1 - exp(-t/tau) %.3g deg", worst / kDeg);
  CHECK(worst < 1e-3 * kDeg);  // RK4 at h / tau = 0.25: ~1e-5 of the step
  DOUBLES_EQUAL(10 * kDeg, sim.state.rudder_servo_rad, 1e-12);
}

// Without a time constant the surface is where the slew-limited servo puts it (as before).
TEST(ManoeuvringActuators, NoLagMovesTheSurfaceWithItsServo) {
  auto p = vehicle("config/vehicles/ssn.toml");
  Sim sim(p);
  sim.state.pos_ned_m = {0, 0, 50};
  sim.orders.rudder_rad = 10 * kDeg;
  sim.tick(0.1);
  DOUBLES_EQUAL(p.actuators.rudder_rate_rps * 0.1, sim.state.rudder_rad, 1e-12);
  DOUBLES_EQUAL(sim.state.rudder_servo_rad, sim.state.rudder_rad, 0.0);
}

// With a lag and a slew limit the surface trails the ramp by tau once settled.
TEST(ManoeuvringActuators, LaggedSurfaceTrailsASlewRampByItsTimeConstant) {
  auto p = vehicle("config/vehicles/ssn.toml");
  p.actuators.stern_planes_time_constant_s = 0.5;
  Sim sim(p);
  sim.state.pos_ned_m = {0, 0, 50};
  sim.orders.stern_planes_rad = 20 * kDeg;
  sim.run(3.0, 20);  // ramp at 4 deg/s for 3 s: servo at 12 deg
  const double rate = p.actuators.stern_planes_rate_rps;
  // Ramp response of a first-order lag: x = rate (t - tau (1 - exp(-t/tau))), servo
  // advanced each tick before the sub-steps (a zero-order hold of the ramp).
  DOUBLES_EQUAL(rate * 3.0, sim.state.stern_planes_servo_rad, 1e-9);
  const double lagged = sim.state.stern_planes_servo_rad - sim.state.stern_planes_rad;
  DOUBLES_EQUAL(rate * 0.5, lagged, rate * 0.05);
}

TEST_GROUP(ManoeuvringWake){};

namespace {

// The wake terms of reference §2.5 for epsilon `eps`, written out term by term.
dynamics::Vec6 wake_terms(const dynamics::VehicleParams& p, const dynamics::State& st, double eps) {
  const auto& c = p.c;
  const double l = p.length_m, r2 = 0.5 * p.rho_kgpm3 * l * l, r3 = r2 * l, r4 = r3 * l;
  const double u = st.nu[0], w = st.nu[2], pp = st.nu[3], q = st.nu[4], ds = st.stern_planes_rad;
  const double uu = u * std::fabs(u);
  dynamics::Vec6 f = dynamics::Vec6::Zero();
  f[0] = r3 * c.X_qdsn * u * q * ds * eps + r2 * (c.X_wdsn * u * w * ds + c.X_dsdsn * uu * ds * ds) * eps;
  f[2] = r3 * c.Z_qn * u * q * eps + r2 * (c.Z_wn * u * w + c.Z_dsn * uu * ds) * eps;
  f[3] = r4 * c.K_pn * u * pp * eps;
  f[4] = r4 * c.M_qn * u * q * eps + r3 * (c.M_wn * u * w + c.M_dsn * uu * ds) * eps;
  return f;
}

// Healey & Lienard's epsilon for eta = s n / u.
double healey_epsilon(double ct1, double eta, double sgn_n, double sgn_u) {
  const double ct = ct1 * eta * std::fabs(eta);
  return -1.0 + sgn_n / sgn_u * (std::sqrt(ct + 1.0) - 1.0) / (std::sqrt(ct1 + 1.0) - 1.0);
}

dynamics::State wake_state(double u, double rpm) {
  dynamics::State s;
  s.pos_ned_m = {0, 0, 60};
  s.nu << u, 0.05, 0.12, 0.02, -0.03, 0.04;
  s.rpm = rpm;
  s.stern_planes_rad = 0.15;
  s.rudder_rad = -0.1;
  return s;
}

}  // namespace

// At the self-propulsion point (s n = u, eta = 1) epsilon is 0: with the wake terms set,
// the forces are Brutzman's bit for bit. No shipped vehicle has wake terms.
TEST(ManoeuvringWake, SelfPropulsionPointGivesEpsilonZeroAndBrutzmansForcesBitForBit) {
  for (const char* path : kShipped) CHECK_TEXT(!dynamics::Model(vehicle(path)).wake_terms(), path);
  const auto p0 = vehicle("config/vehicles/suboff.toml");
  const auto pw = with_wake_terms(p0);
  const dynamics::Model m0(p0), mw(pw);
  CHECK(mw.wake_terms());
  for (double frac : {0.3, 0.75, 1.0}) {
    const double rpm = frac * p0.max_rpm;
    const double u = p0.speed_per_rpm_mps * rpm;
    CHECK_EQUAL(0.0, mw.wake_epsilon_u(u, rpm));
    const auto s = wake_state(u, rpm);
    const auto f0 = m0.forces(s), fw = mw.forces(s);
    for (int k = 0; k < 6; ++k) CHECK_EQUAL(std::bit_cast<uint64_t>(f0[k]), std::bit_cast<uint64_t>(fw[k]));
  }
}

// Off the self-propulsion point the wake terms add exactly Healey's epsilon times each
// term: doubled shaft speed (eta = 2), half (eta = 1/2), stopped (epsilon = -1), and
// going astern with the shaft ahead (eta = -1).
TEST(ManoeuvringWake, ShaftSpeedScalesTheWakeTermsAsHealeysFormula) {
  const auto p0 = vehicle("config/vehicles/suboff.toml");
  const auto pw = with_wake_terms(p0);
  const dynamics::Model m0(p0), mw(pw);
  const double n0 = 0.75 * p0.max_rpm, u0 = p0.speed_per_rpm_mps * n0;
  struct Case {
    const char* what;
    double u, rpm, eps;
  };
  const double ct1 = pw.wake_ct1;
  const Case cases[] = {
      {"shaft doubled, eta 2", u0, 2 * n0, healey_epsilon(ct1, 2.0, 1, 1)},
      {"shaft halved, eta 1/2", u0, 0.5 * n0, healey_epsilon(ct1, 0.5, 1, 1)},
      {"shaft stopped", u0, 0.0, -1.0},
      {"astern, shaft ahead, eta -1", -u0, n0, healey_epsilon(ct1, -1.0, 1, -1)},
      {"astern, shaft astern, eta 1", -u0, -n0, 0.0},
  };
  // Written out for eta = 2: C_t = 4 C_t1, epsilon = (sqrt(4 C_t1 + 1) - 1)/(sqrt(C_t1 + 1) - 1) - 1.
  DOUBLES_EQUAL((std::sqrt(4 * ct1 + 1) - 1) / (std::sqrt(ct1 + 1) - 1) - 1, cases[0].eps, 1e-15);
  CHECK(cases[0].eps > 2.5 && cases[0].eps < 3.0);  // 2.73 for C_t1 = 0.112
  for (const auto& k : cases) {
    const auto s = wake_state(k.u, k.rpm);
    const dynamics::Vec6 got = mw.forces(s) - m0.forces(s);
    const dynamics::Vec6 want = wake_terms(pw, s, k.eps);
    std::printf("\n  %-30s epsilon %+.6f: Z wake %+.6g N (want %+.6g), M wake %+.6g N m (want %+.6g)", k.what, k.eps,
                got[2], want[2], got[4], want[4]);
    CHECK_TEXT(want.norm() > 1.0 || k.eps == 0.0, k.what);  // the case exercises the terms
    for (int i = 0; i < 6; ++i) {
      DOUBLES_EQUAL(want[i], got[i], 1e-9 * (std::fabs(m0.forces(s)[i]) + std::fabs(want[i])) + 1e-9);
    }
  }
  // The stern-plane (fin) force alone: rho/2 L^2 Z_dsn u^2 delta_s epsilon, with q = w = 0.
  auto s = wake_state(u0, 2 * n0);
  s.nu << u0, 0, 0, 0, 0, 0;
  const double fin = 0.5 * pw.rho_kgpm3 * pw.length_m * pw.length_m * pw.c.Z_dsn * u0 * u0 * 0.15 * cases[0].eps;
  DOUBLES_EQUAL(fin, mw.forces(s)[2] - m0.forces(s)[2], 1e-9 * std::fabs(fin));
}

// epsilon u is finite where epsilon is not (u -> 0), and continuous where the model
// switches from the published form to the one without the division (|eta| = 1000).
TEST(ManoeuvringWake, EpsilonTimesSurgeIsFiniteAtRestAndContinuous) {
  const auto pw = with_wake_terms(vehicle("config/vehicles/suboff.toml"));
  const dynamics::Model mw(pw);
  const double n = 0.5 * pw.max_rpm, sn = pw.speed_per_rpm_mps * n;
  const double d = std::sqrt(pw.wake_ct1 + 1) - 1;
  // At rest with the shaft turning: sgn(n) sqrt(C_t1) |s n| / D (the limit u -> 0+).
  DOUBLES_EQUAL(std::sqrt(pw.wake_ct1) * sn / d, mw.wake_epsilon_u(0.0, n), 1e-12 * sn / d);
  CHECK_EQUAL(0.0, mw.wake_epsilon_u(0.0, 0.0));
  CHECK(std::isfinite(mw.wake_epsilon_u(1e-300, n)));
  CHECK(std::isfinite(mw.wake_epsilon_u(-1e-300, -n)));
  for (double sign : {1.0, -1.0}) {  // ahead, and astern with the shaft astern
    const double at = sign * sn / 1e3;  // eta = 1000: the published form
    const double a = mw.wake_epsilon_u(at, sign * n), b = mw.wake_epsilon_u(at * (1 - 1e-12), sign * n);
    DOUBLES_EQUAL(a, b, 1e-9 * std::fabs(a) + 1e-15);
    // ... and both equal the published epsilon times u there.
    DOUBLES_EQUAL(healey_epsilon(pw.wake_ct1, 1e3, sign, sign) * at, a, 1e-12 * std::fabs(a));
  }
  // The shaft reversed hard against the flow (C_t < -1): finite, the root taken as 0.
  CHECK(std::isfinite(mw.wake_epsilon_u(0.01 * sn, -n)));
}

// A boat with wake terms runs deterministically, and they change its motion.
TEST(ManoeuvringWake, WakeTermsRunDeterministicallyAndAct) {
  const auto p0 = vehicle("config/vehicles/suboff.toml");
  const auto pw = with_wake_terms(p0);
  Sim a(pw), b(pw), c(p0);
  for (Sim* s : {&a, &b, &c}) {
    s->state.pos_ned_m = {0, 0, 50};
    s->state.nu[0] = 0.5 * p0.max_rpm * p0.speed_per_rpm_mps;
    s->state.rpm = 0.5 * p0.max_rpm;
    s->run(300, 10, [&p0](Sim& x) { orders_at(x.t_s, p0, x.orders); });
  }
  CHECK_EQUAL(0, a.faults + b.faults + c.faults);
  CHECK(a.state.pos_ned_m == b.state.pos_ned_m && a.state.nu == b.state.nu);
  CHECK(a.state.pos_ned_m.allFinite());
  const double dz = std::fabs(a.state.pos_ned_m.z() - c.state.pos_ned_m.z());
  std::printf("\n  wake terms change the depth after 300 s by %.3f m", dz);
  CHECK(dz > 0.01);
}

TEST_GROUP(ManoeuvringForceParts){};

// Model::force_parts (keel batch --forces): each term in its part. The thrust is the
// propulsion part and nothing else; the control part is what the surfaces add and vanishes
// with them; the rigid-body part vanishes without rotation; forces() is the sum.
TEST(ManoeuvringForceParts, EachTermIsInItsPart) {
  const auto p = vehicle("config/vehicles/suboff.toml");
  const dynamics::Model m(p);
  dynamics::State s;
  s.pos_ned_m = {0, 0, 60};
  s.nu << 2.0, 0.1, 0.05, 0.01, 0.02, 0.03;
  s.rudder_rad = 0.1;
  s.stern_planes_rad = 0.05;
  s.rpm = 0.6 * p.max_rpm;
  const auto fp = m.force_parts(s);
  const auto total = m.forces(s);
  for (int i = 0; i < 6; ++i) CHECK_EQUAL(std::bit_cast<uint64_t>(fp.total()[i]), std::bit_cast<uint64_t>(total[i]));
  // Thrust rho/2 L^2 C_d0 s^2 n|n| (one centreline shaft), in surge only.
  const double l2 = 0.5 * p.rho_kgpm3 * p.length_m * p.length_m, sp = p.speed_per_rpm_mps;
  DOUBLES_EQUAL(l2 * p.c.C_d0 * sp * sp * s.rpm * s.rpm, fp.propulsion[0], 1e-12 * fp.propulsion[0]);
  for (int i = 1; i < 6; ++i) CHECK_EQUAL(0.0, fp.propulsion[i]);
  // The surfaces at zero: no control force, every other part as before.
  auto s0 = s;
  s0.rudder_rad = s0.stern_planes_rad = 0.0;
  const auto f0 = m.force_parts(s0);
  CHECK(f0.control.isZero(0.0));
  CHECK(fp.control.norm() > 1.0);
  CHECK(f0.hull == fp.hull && f0.cross_flow == fp.cross_flow && f0.rigid_body == fp.rigid_body &&
        f0.restoring == fp.restoring && f0.propulsion == fp.propulsion);
  // The stern rudder's side force rho/2 L^2 u|u| Y_uu_delta_rs delta_rs, delta_rs = -rudder.
  DOUBLES_EQUAL(l2 * 4.0 * p.c.Y_uu_delta_rs * -0.1, fp.control[1], 1e-12 * std::fabs(fp.control[1]));
  // The shaft stopped: only propulsion changes; no rotation: no rigid-body moment.
  auto sn = s;
  sn.rpm = 0.0;
  const auto fn = m.force_parts(sn);
  CHECK(fn.propulsion.isZero(0.0) && fn.hull == fp.hull && fn.control == fp.control);
  auto sr = s;
  sr.nu.tail<3>().setZero();
  CHECK(m.force_parts(sr).rigid_body.isZero(0.0));
  CHECK(fp.cross_flow == m.cross_flow(s.nu));
  // The resistance is hull: at u alone, X_hull = -rho/2 L^2 C_d0 u|u| (+ X_uu u|u|).
  auto su = s0;
  su.nu << 2.0, 0, 0, 0, 0, 0;
  DOUBLES_EQUAL(-l2 * (p.c.C_d0 - p.c.X_uu) * 4.0, m.force_parts(su).hull[0], 1e-12 * l2 * p.c.C_d0 * 4.0);
}
