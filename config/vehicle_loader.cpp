#include "config/vehicle_loader.hpp"

#include "config/sensors_loader.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "dynamics/model.hpp"

namespace keel::config {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 3.14159265358979323846 / 180.0;

bool is_zero_coefficient(std::string_view n) {
  for (auto z : dynamics::kZeroCoefficients) {
    if (z == n) return true;
  }
  return false;
}

// Physical sanity of the coefficients (the sign table of docs/vehicle-schema.md): each
// failure is an error naming the key and the rule; a control-surface term that can never
// act (its surface is missing) is a warning naming the key.
void check_coefficient_signs(Table& a, const dynamics::Coefficients& c) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  auto rule = [&](bool ok, std::string_view key, double v, const std::string& what) {
    if (!ok) a.error(key, what + " (it is " + num(v) + ")");
  };
  // Added mass: the fluid adds mass and inertia, so each diagonal (nondimensional,
  // M_A = -rho/2 L^n X_u_dot) is negative, or 0 where the set does not model it.
  const std::pair<std::string_view, double> diag[] = {
      {"X_u_dot", c.X_u_dot}, {"Y_v_dot", c.Y_v_dot}, {"Z_w_dot", c.Z_w_dot},
      {"K_p_dot", c.K_p_dot}, {"M_q_dot", c.M_q_dot}, {"N_r_dot", c.N_r_dot}};
  for (const auto& [k, v] : diag) {
    rule(v <= 0.0, k, v,
         "rule added-mass diagonals negative: an added-mass diagonal must be <= 0 (the fluid adds "
         "mass: M_A = -rho/2 L^n * coefficient)");
  }
  rule(c.C_d0 > 0.0, "C_d0", c.C_d0,
       "rule thrust forward: ahead rpm must push the boat forward (thrust rho/2 L^2 C_d0 s^2 n|n| "
       "balances the resistance rho/2 L^2 C_d0 u|u|), so C_d0 must be > 0");
  const dynamics::Surfaces sf = dynamics::surfaces_of(c);
  if (sf.stern_rudder) {
    rule(c.N_uu_delta_rs > 0.0, "N_uu_delta_rs", c.N_uu_delta_rs,
         "rule right rudder yaws the bow to starboard: N_uu_delta_rs enters the yaw equation with a "
         "minus sign (Brutzman: N = ... - u|u| N_uu_delta_rs delta_rs, delta_rs = -rudder), so the "
         "file holds -dN'/d(delta_rs) and it must be > 0; a set written with +dN'/d(delta) has it "
         "reversed");
    rule(c.Y_uu_delta_rs >= 0.0, "Y_uu_delta_rs", c.Y_uu_delta_rs,
         "rule right rudder pushes the stern to port: the stern rudder is aft of the origin, so the "
         "side force that yaws the bow to starboard is to port (Y = u|u| Y_uu_delta_rs delta_rs, "
         "delta_rs = -rudder): Y_uu_delta_rs must be >= 0");
  }
  if (sf.bow_rudder) {
    rule(c.N_uu_delta_rb > 0.0, "N_uu_delta_rb", c.N_uu_delta_rb,
         "rule right rudder yaws the bow to starboard: N = ... + u|u| N_uu_delta_rb delta_rb with "
         "delta_rb = +rudder, so N_uu_delta_rb must be > 0");
    rule(c.Y_uu_delta_rb >= 0.0, "Y_uu_delta_rb", c.Y_uu_delta_rb,
         "rule right rudder pushes the bow to starboard: the bow rudder is forward of the origin "
         "(Y = u|u| Y_uu_delta_rb delta_rb, delta_rb = +rudder): Y_uu_delta_rb must be >= 0");
  }
  if (sf.stern_planes) {
    rule(c.M_uu_delta_stern < 0.0, "M_uu_delta_stern", c.M_uu_delta_stern,
         "rule dive planes pitch the bow down: stern planes to dive (delta_s = +stern_planes) must "
         "give a nose-down moment, so M_uu_delta_stern must be < 0");
    rule(c.Z_uu_delta_s <= 0.0, "Z_uu_delta_s", c.Z_uu_delta_s,
         "rule dive planes lift the stern: stern planes to dive push the stern up (Z < 0 aft of "
         "the origin), so Z_uu_delta_s must be <= 0");
  }
  if (sf.bow_planes) {
    rule(c.M_uu_delta_bow > 0.0, "M_uu_delta_bow", c.M_uu_delta_bow,
         "rule dive planes pitch the bow down: fairwater planes to dive (delta_b = -fairwater) must "
         "give a nose-down moment, so M_uu_delta_bow must be > 0");
    rule(c.Z_uu_delta_b <= 0.0, "Z_uu_delta_b", c.Z_uu_delta_b,
         "rule dive planes push the bow down: fairwater planes to dive push the bow down (Z > 0 "
         "forward of the origin, delta_b = -fairwater), so Z_uu_delta_b must be <= 0");
  }
  // Terms of a surface the vehicle does not have can never act.
  auto cannot_act = [&](std::string_view key, double v, bool has, const char* surface) {
    if (v == 0.0 || has) return;
    a.diagnostics().warning(a.file(), a.line_of(key), a.path(key),
                            "is " + num(v) + " but can never act: the vehicle has no " + surface +
                                " (its force and moment coefficients are 0), so Keel applies no "
                                "term of it; set it to 0 or give the surface");
  };
  const bool rudder = sf.stern_rudder || sf.bow_rudder;
  const char* rudders = "rudder (Y/N_uu_delta_rb, Y/N_uu_delta_rs)";
  cannot_act("X_uu_delta_r_delta_r", c.X_uu_delta_r_delta_r, rudder, rudders);
  cannot_act("X_ur_delta_rudder", c.X_ur_delta_rudder, rudder, rudders);
  cannot_act("X_uv_delta_rudder", c.X_uv_delta_rudder, rudder, rudders);
  const char* bow = "bow (fairwater) planes (Z_uu_delta_b, M_uu_delta_bow)";
  cannot_act("X_uu_delta_b_delta_b", c.X_uu_delta_b_delta_b, sf.bow_planes, bow);
  cannot_act("X_uq_delta_bow", c.X_uq_delta_bow, sf.bow_planes, bow);
  cannot_act("X_uw_delta_bow", c.X_uw_delta_bow, sf.bow_planes, bow);
  const char* stern = "stern planes (Z_uu_delta_s, M_uu_delta_stern)";
  cannot_act("X_uu_delta_s_delta_s", c.X_uu_delta_s_delta_s, sf.stern_planes, stern);
  cannot_act("X_uq_delta_stern", c.X_uq_delta_stern, sf.stern_planes, stern);
  cannot_act("X_uw_delta_stern", c.X_uw_delta_stern, sf.stern_planes, stern);
  cannot_act("K_uu_planes", c.K_uu_planes, sf.stern_planes || sf.bow_planes, "planes");
}

// Healey & Lienard's propeller-wake (epsilon) terms: nonzero ones need [propeller] C_t1
// (an error at the first, naming the key); a term with delta_s on a boat without stern
// planes can never act, nor C_t1 without wake terms (warnings).
void check_wake_terms(Table& a, Table& root, const dynamics::VehicleParams& p) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  const dynamics::Coefficients& c = p.c;
  const bool stern = dynamics::surfaces_of(c).stern_planes;
  bool any = false;
  for (const auto& w : dynamics::kWakeCoefficientInfo) {
    const double v = c.*w.member;
    if (v == 0.0) continue;
    if (!any && !(p.wake_ct1 > 0.0)) {
      a.error(w.name, "is " + num(v) +
                          ", a propeller-wake (epsilon) term, but the file has no [propeller] "
                          "C_t1 (the propeller's thrust loading at the self-propulsion point, "
                          "Healey & Lienard's 0.008 L^2/2) that epsilon(n) needs; give it, or "
                          "set every wake term to 0 (Brutzman's epsilon = 0)");
    }
    any = true;
    const bool has_ds = w.name == "X_qdsn" || w.name == "X_wdsn" || w.name == "X_dsdsn" ||
                        w.name == "Z_dsn" || w.name == "M_dsn";
    if (has_ds && !stern) {
      a.diagnostics().warning(a.file(), a.line_of(w.name), a.path(w.name),
                              "is " + num(v) +
                                  " but can never act: the vehicle has no stern planes "
                                  "(Z_uu_delta_s, M_uu_delta_stern), and this wake term "
                                  "multiplies delta_s; set it to 0 or give the surface");
    }
  }
  if (!any && p.wake_ct1 > 0.0) {
    auto t = root.table("propeller", false);
    if (t) {
      root.diagnostics().warning(t->file(), t->line_of("C_t1"), t->path("C_t1"),
                                 "is " + num(p.wake_ct1) +
                                     " but can never act: the file has no propeller-wake "
                                     "(epsilon) term (X_qdsn ... M_dsn are all 0)");
    }
  }
}

}  // namespace

bool looks_like_vehicle(const std::string& text) {
  return text.find("[appendix]") != std::string::npos && text.find("[stations]") != std::string::npos;
}

std::optional<VehicleFile> load_vehicle(const std::string& text, const std::string& file,
                                        Diagnostics& diag) {
  auto doc = Document::parse_text(text, file, diag);
  if (!doc) return std::nullopt;
  return load_vehicle(doc->root(), diag);
}

std::optional<VehicleFile> load_vehicle(Table root, Diagnostics& diag) {
  const size_t errors_before = diag.lines().size();
  VehicleFile vf;
  dynamics::VehicleParams& p = vf.params;
  if (auto v = root.table("vehicle")) {
    vf.name = v->string("name");
    vf.origin = v->string("origin", std::string{});
    (void)v->string("notes", std::string{});
    v->finish();
  }
  // Healey & Lienard's propeller-wake factor (optional; read before [appendix], whose
  // wake coefficients need it).
  if (auto t = root.table("propeller", false)) {
    p.wake_ct1 = t->quantity("C_t1", Dimension::kNone, 1e-6, 1e3, true);
    t->finish();
  }
  auto a = root.table("appendix");
  if (a) {
    using D = Dimension;
    p.weight_n = a->quantity("Weight", D::kForce, 1e-6, kInf, true);
    p.buoyancy_n = a->quantity("Buoyancy", D::kForce, 1e-6, kInf, true);
    p.mbt_weight_n = a->quantity("MBT_Weight", D::kForce, 0.0, kInf, true);
    p.length_m = a->quantity("L", D::kLength, 1e-3, 1e4, true);
    p.g_mps2 = a->quantity("g", D::kAcceleration, 1.0, 100.0, true);
    p.rho_kgpm3 = a->quantity("rho", D::kDensity, 1.0, 1e5, true);
    const double m = a->quantity("m", D::kMass, 1e-9, kInf, true);
    if (p.g_mps2 > 0 && std::fabs(m - p.weight_n / p.g_mps2) > 1e-6 * m) {
      a->error("m", "is not Weight / g (" + std::to_string(p.weight_n / p.g_mps2) +
                        " kg); the file's mass and weight disagree");
    }
    const double L = p.length_m;
    p.ix = a->quantity("I_x", D::kInertia, 1e-12, kInf, true);
    p.iy = a->quantity("I_y", D::kInertia, 1e-12, kInf, true);
    p.iz = a->quantity("I_z", D::kInertia, 1e-12, kInf, true);
    p.ixy = a->quantity("I_xy", D::kInertia, -kInf, kInf, true);
    p.ixz = a->quantity("I_xz", D::kInertia, -kInf, kInf, true);
    p.iyz = a->quantity("I_yz", D::kInertia, -kInf, kInf, true);
    const char* cg[] = {"x_G", "y_G", "z_G"};
    const char* cb[] = {"x_B", "y_B", "z_B"};
    for (size_t i = 0; i < 3; ++i) {
      p.r_g_m[i] = a->quantity(cg[i], D::kLength, -L, L, true);
      p.r_b_m[i] = a->quantity(cb[i], D::kLength, -L, L, true);
    }
    p.x_bow_vertical_m = a->quantity("x_bow_vertical", D::kLength, -L, L, true);
    p.x_stern_vertical_m = a->quantity("x_stern_vertical", D::kLength, -L, L, true);
    p.x_bow_lateral_m = a->quantity("x_bow_lateral", D::kLength, -L, L, true);
    p.x_stern_lateral_m = a->quantity("x_stern_lateral", D::kLength, -L, L, true);
    p.y_port_propeller_m = a->quantity("y_port_propeller", D::kLength, -L, L, true);
    p.y_stbd_propeller_m = a->quantity("y_stbd_propeller", D::kLength, -L, L, true);
    p.x_rb_m = a->quantity("x_rb", D::kLength, -L, L, true);
    p.x_rs_m = a->quantity("x_rs", D::kLength, -L, L, true);
    p.hull_height_m = a->quantity("H", D::kLength, 1e-6, L, true);
    (void)a->quantity("nose_length", D::kLength, 0.0, L, true);
    const double thrusters = a->quantity("THRUSTERS", D::kNone, 0.0, 1.0, true);
    if (thrusters != 0.0) {
      a->error("THRUSTERS", "cross-body thrusters are not modelled by Keel; must be 0 (FALSE)");
    }
    p.speed_per_rpm_mps = a->quantity("speed_per_rpm", D::kSpeedPerRpm, 1e-9, 100.0, true);
    p.max_rpm = a->quantity("MAX_RPM", D::kRotationRate, 1e-6, 1e6, true);
    const double sections = a->quantity("cross_sections", D::kNone, 2.0,
                                        static_cast<double>(dynamics::kMaxStations), true);
    for (const auto& ci : dynamics::kCoefficientInfo) {
      const double v = a->quantity(ci.name, D::kNone, -1e3, 1e3, true);
      p.c.*ci.member = v;
      if (is_zero_coefficient(ci.name) && v != 0.0) {
        a->error(ci.name,
                 "must be 0: Keel does not model this term (the _prop constants are \"no longer "
                 "applicable\")");
      }
    }
    check_coefficient_signs(*a, p.c);
    check_wake_terms(*a, root, p);
    // Stations.
    if (auto s = root.table("stations")) {
      auto xx = s->quantities("xx", D::kLength, 2, dynamics::kMaxStations, -L, L, true);
      auto hh = s->quantities("hh", D::kLength, 2, dynamics::kMaxStations, 0.0, L, true);
      auto bb = s->quantities("bb", D::kLength, 2, dynamics::kMaxStations, 0.0, L, true);
      if (xx.size() != hh.size() || xx.size() != bb.size()) {
        s->error("xx", "xx, hh and bb must have the same number of entries (" +
                           std::to_string(xx.size()) + ", " + std::to_string(hh.size()) + ", " +
                           std::to_string(bb.size()) + ")");
      } else if (!xx.empty()) {
        for (size_t i = 1; i < xx.size(); ++i) {
          if (!(xx[i] > xx[i - 1])) {
            s->error("xx", "stations must increase strictly from stern to bow (entry " +
                               std::to_string(i) + ")");
            break;
          }
        }
        if (static_cast<double>(xx.size()) != sections) {
          a->error("cross_sections", "is " + std::to_string(static_cast<long>(sections)) +
                                         " but [stations] has " + std::to_string(xx.size()) +
                                         " entries");
        }
        p.stations.count = xx.size();
        for (size_t i = 0; i < xx.size() && i < dynamics::kMaxStations; ++i) {
          p.stations.x_m[i] = xx[i];
          p.stations.h_m[i] = hh[i];
          p.stations.b_m[i] = bb[i];
        }
      }
      s->finish();
    }
    a->finish();
  } else {
    (void)root.table("stations", false);
  }

  const double L = p.length_m > 0 ? p.length_m : 1.0;
  if (auto t = root.table("tanks")) {
    using D = Dimension;
    p.tanks.fwd_capacity_n = t->quantity("fwd_capacity", D::kForce, 0.0, kInf, true);
    p.tanks.aft_capacity_n = t->quantity("aft_capacity", D::kForce, 0.0, kInf, true);
    p.tanks.fwd_x_m = t->quantity("fwd_x", D::kLength, -L, L, true);
    p.tanks.aft_x_m = t->quantity("aft_x", D::kLength, -L, L, true);
    p.tanks.z_m = t->quantity("z", D::kLength, -L, L, true);
    p.tanks.flood_rate_per_s = t->quantity("flood_rate", D::kPerSecond, 0.0, 10.0, true);
    p.tanks.blow_rate_surface_per_s = t->quantity("blow_rate_surface", D::kPerSecond, 0.0, 10.0, true);
    p.tanks.atmosphere_pa = t->quantity("atmosphere", D::kPressure, 1e3, 1e7, true);
    if (p.tanks.fwd_capacity_n + p.tanks.aft_capacity_n >= p.weight_n && p.weight_n > 0) {
      t->error("fwd_capacity", "the tanks hold more water than the boat weighs flooded (Weight)");
    }
    t->finish();
  }
  if (auto t = root.table("actuators")) {
    using D = Dimension;
    auto& ac = p.actuators;
    ac.rudder_limit_rad = t->quantity("rudder_limit", D::kAngle, 1e-3, 90 * kDeg, true);
    ac.rudder_rate_rps = t->quantity("rudder_rate", D::kAngularRate, 1e-4, 100.0, true);
    ac.stern_planes_limit_rad = t->quantity("stern_planes_limit", D::kAngle, 1e-3, 90 * kDeg, true);
    ac.stern_planes_rate_rps = t->quantity("stern_planes_rate", D::kAngularRate, 1e-4, 100.0, true);
    ac.fairwater_planes_limit_rad = t->quantity("fairwater_planes_limit", D::kAngle, 1e-3, 90 * kDeg, true);
    ac.fairwater_planes_rate_rps = t->quantity("fairwater_planes_rate", D::kAngularRate, 1e-4, 100.0, true);
    ac.shaft_time_constant_s = t->quantity("shaft_time_constant", D::kTime, 0.0, 1e3, true);
    // Optional first-order lags of the surfaces behind their servo commands (0: none).
    auto lag = [&](const char* key) {
      return t->has(key) ? t->quantity(key, D::kTime, 0.0, 100.0, true) : 0.0;
    };
    ac.rudder_time_constant_s = lag("rudder_time_constant");
    ac.stern_planes_time_constant_s = lag("stern_planes_time_constant");
    ac.fairwater_planes_time_constant_s = lag("fairwater_planes_time_constant");
    auto eot = t->quantities("eot_rpm", D::kRotationRate, 9, 9, -p.max_rpm, p.max_rpm, true);
    for (size_t i = 0; i < eot.size() && i < ac.eot_rpm.size(); ++i) ac.eot_rpm[i] = eot[i];
    t->finish();
  }
  if (auto t = root.table("integrator")) {
    p.max_step_s = t->quantity("max_step", Dimension::kTime, 1e-4, 1.0, true);
    t->finish();
  }
  if (auto t = root.table("periscope", false)) read_periscope(*t, p.hull_height_m, vf.periscope);
  if (auto t = root.table("weapons", false)) {
    vf.has_weapons = true;
    read_weapons_table(*t, vf.weapons, vf.weapon_files);
  }
  if (auto t = root.table("surface")) {
    p.surface_damping_ratio = t->quantity("damping_ratio", Dimension::kNone, 0.0, 2.0, true);
    t->finish();
  }
  root.finish();
  if (diag.lines().size() != errors_before) return std::nullopt;

  // Whole-vehicle checks: the mass matrix must be invertible for every tank level.
  dynamics::Model model(p);
  for (double level : {1.0, 0.0}) {
    model.set_tank_levels(level, level);
    const auto& mm = model.mass_matrix();
    bool ok = mm.allFinite() && model.mass_inverse().allFinite();
    for (int i = 0; i < 6 && ok; ++i) ok = mm(i, i) > 0.0;
    if (ok) ok = std::fabs(mm.determinant()) > 0.0 && (mm * model.mass_inverse() - dynamics::Mat6::Identity()).norm() < 1e-6;
    // Positive definite: the kinetic energy 1/2 nu' M nu of any motion is positive (the
    // symmetric part of M, scaled to a unit diagonal, has a Cholesky factor).
    if (ok) {
      dynamics::Mat6 sym = 0.5 * (mm + mm.transpose());
      const dynamics::Vec6 d = sym.diagonal().cwiseSqrt().cwiseInverse();
      sym = d.asDiagonal() * sym * d.asDiagonal();
      Eigen::LLT<dynamics::Mat6> llt(sym);
      if (llt.info() != Eigen::Success) {
        diag.error(root.file(), 1, "appendix",
                   std::string("rule mass matrix positive definite: the mass matrix (rigid body + added "
                               "mass) with the tanks ") +
                       (level > 0 ? "flooded" : "empty") +
                       " is not positive definite (some motion would have negative kinetic energy); "
                       "check the inertias and the off-diagonal *_dot coefficients");
        return std::nullopt;
      }
    }
    if (!ok) {
      diag.error(root.file(), 1, "appendix",
                 std::string("the mass matrix (rigid body + added mass) is not invertible with the tanks ") +
                     (level > 0 ? "flooded" : "empty") + "; check the inertias and the *_dot coefficients");
      return std::nullopt;
    }
  }
  if (model.hull_volume_m3() <= 0.0) {
    diag.error(root.file(), 1, "stations", "the station table encloses no volume");
    return std::nullopt;
  }
  return vf;
}

}  // namespace keel::config
