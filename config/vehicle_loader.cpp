#include "config/vehicle_loader.hpp"

#include "config/sensors_loader.hpp"

#include <cmath>
#include <limits>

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
                 "applicable\", the propeller-wake epsilon terms are \"no longer used\")");
      }
    }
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
