// Vehicle parameters of the NPS AUV hydrodynamic model (Healey & Lienard 1993, Brutzman
// 1994), in SI. Filled at configure by config/vehicle_loader from a vehicle file; the
// model (dynamics/model.hpp) never sees a file, a unit name or British units.
//
// The nondimensional coefficients keep the names of the legacy UUVmodel.H files
// (Appendices A and B of the thesis) so that a file, the importer and the equations can
// be traced to each other by name. KEEL_DYN_COEFFICIENTS lists every one of them, once.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace keel::dynamics {

// Every nondimensional coefficient of UUVmodel.H. X(name) for each.
#define KEEL_DYN_COEFFICIENTS(X)                                                              \
  /* surge */                                                                                \
  X(X_u_dot) X(X_v_dot) X(X_w_dot) X(X_p_dot) X(X_q_dot) X(X_r_dot) X(X_uu) X(X_vv) X(X_ww)  \
  X(X_pp) X(X_qq) X(X_rr) X(X_prop) X(X_uu_delta_b_delta_b) X(X_uu_delta_s_delta_s)           \
  X(X_uu_delta_r_delta_r) X(X_pr) X(X_wq) X(X_vp) X(X_vr) X(X_uq_delta_bow)                   \
  X(X_uq_delta_stern) X(X_ur_delta_rudder) X(X_uv_delta_rudder) X(X_uw_delta_bow)             \
  X(X_uw_delta_stern) X(X_qdsn) X(X_wdsn) X(X_dsdsn) X(C_d0)                                  \
  /* sway */                                                                                 \
  X(Y_u_dot) X(Y_v_dot) X(Y_w_dot) X(Y_p_dot) X(Y_q_dot) X(Y_r_dot) X(Y_uu) X(Y_uv) X(Y_uw)  \
  X(Y_up) X(Y_uq) X(Y_ur) X(Y_uu_delta_rb) X(Y_uu_delta_rs) X(Y_pq) X(Y_qr) X(Y_vq) X(Y_wp)   \
  X(Y_wr) X(Y_vw) X(C_dy)                                                                     \
  /* heave */                                                                                \
  X(Z_u_dot) X(Z_v_dot) X(Z_w_dot) X(Z_p_dot) X(Z_q_dot) X(Z_r_dot) X(Z_vv) X(Z_uw) X(Z_up)  \
  X(Z_uq) X(Z_rr) X(Z_pp) X(Z_uu_delta_b) X(Z_uu_delta_s) X(Z_pr) X(Z_vp) X(Z_vr) X(Z_qn)    \
  X(Z_wn) X(Z_dsn) X(C_dz)                                                                    \
  /* roll */                                                                                 \
  X(K_u_dot) X(K_v_dot) X(K_w_dot) X(K_p_dot) X(K_q_dot) X(K_r_dot) X(K_uu) X(K_uv) X(K_uw)  \
  X(K_up) X(K_uq) X(K_ur) X(K_uu_planes) X(K_pq) X(K_qr) X(K_vq) X(K_wp) X(K_wr) X(K_vw)      \
  X(K_prop) X(K_pn) X(K_pp) X(K_p)                                                            \
  /* pitch */                                                                                \
  X(M_u_dot) X(M_v_dot) X(M_w_dot) X(M_p_dot) X(M_q_dot) X(M_r_dot) X(M_uu) X(M_vv) X(M_uw)  \
  X(M_pp) X(M_rr) X(M_uq) X(M_uu_delta_bow) X(M_uu_delta_stern) X(M_pr) X(M_vp) X(M_vr)       \
  X(M_prop) X(M_qn) X(M_wn) X(M_dsn) X(M_qq) X(M_q)                                           \
  /* yaw */                                                                                  \
  X(N_u_dot) X(N_v_dot) X(N_w_dot) X(N_p_dot) X(N_q_dot) X(N_r_dot) X(N_uu) X(N_uv) X(N_uw)  \
  X(N_up) X(N_uq) X(N_ur) X(N_uu_delta_rb) X(N_uu_delta_rs) X(N_prop) X(N_pq) X(N_qr) X(N_vq) \
  X(N_wp) X(N_wr) X(N_vw) X(N_rr) X(N_r)

// Coefficients the model does not use and that must therefore be zero in a vehicle file:
// the X/K/M/N_prop "constants" ("no longer applicable").
#define KEEL_DYN_ZERO_COEFFICIENTS(X) X(X_prop) X(K_prop) X(M_prop) X(N_prop)

// Healey & Lienard's propeller-wake terms, each multiplied by epsilon(n) (reference
// §2.5; "no longer used in new model" in both appendices, where they are 0 and Brutzman's
// epsilon() returns 0). Nonzero ones need [propeller] C_t1 (VehicleParams::wake_ct1).
#define KEEL_DYN_WAKE_COEFFICIENTS(X) \
  X(X_qdsn) X(X_wdsn) X(X_dsdsn) X(Z_qn) X(Z_wn) X(Z_dsn) X(K_pn) X(M_qn) X(M_wn) X(M_dsn)

// NOLINTBEGIN(readability-identifier-naming): names as in UUVmodel.H, for traceability.
struct Coefficients {
#define KEEL_DYN_FIELD(n) double n = 0.0;
  KEEL_DYN_COEFFICIENTS(KEEL_DYN_FIELD)
#undef KEEL_DYN_FIELD
};
// NOLINTEND(readability-identifier-naming)

// The control surfaces a vehicle has: a surface exists when its side force or moment
// coefficient is nonzero (rudders: Y/N_uu_delta_rb, Y/N_uu_delta_rs; planes:
// Z_uu_delta_b / M_uu_delta_bow for the bow (fairwater) planes, Z_uu_delta_s /
// M_uu_delta_stern for the stern planes). Every control-surface term of the model acts
// only through the surfaces the vehicle has; a term of a missing surface can never act
// (check-config warns about it, config/vehicle_loader.hpp).
struct Surfaces {
  bool bow_rudder = false;
  bool stern_rudder = false;
  bool bow_planes = false;
  bool stern_planes = false;
};
[[nodiscard]] constexpr Surfaces surfaces_of(const Coefficients& c) noexcept {
  Surfaces s;
  s.bow_rudder = c.Y_uu_delta_rb != 0.0 || c.N_uu_delta_rb != 0.0;
  s.stern_rudder = c.Y_uu_delta_rs != 0.0 || c.N_uu_delta_rs != 0.0;
  s.bow_planes = c.Z_uu_delta_b != 0.0 || c.M_uu_delta_bow != 0.0;
  s.stern_planes = c.Z_uu_delta_s != 0.0 || c.M_uu_delta_stern != 0.0;
  return s;
}

struct CoefficientInfo {
  std::string_view name;
  double Coefficients::*member;
};

inline constexpr CoefficientInfo kCoefficientInfo[] = {
#define KEEL_DYN_INFO(n) {#n, &Coefficients::n},
    KEEL_DYN_COEFFICIENTS(KEEL_DYN_INFO)
};
inline constexpr size_t kCoefficientCount = sizeof(kCoefficientInfo) / sizeof(kCoefficientInfo[0]);

inline constexpr std::string_view kZeroCoefficients[] = {
#define KEEL_DYN_ZNAME(n) #n,
    KEEL_DYN_ZERO_COEFFICIENTS(KEEL_DYN_ZNAME)
#undef KEEL_DYN_ZNAME
};

inline constexpr CoefficientInfo kWakeCoefficientInfo[] = {
    KEEL_DYN_WAKE_COEFFICIENTS(KEEL_DYN_INFO)
};
#undef KEEL_DYN_INFO

// True when the set has any propeller-wake (epsilon) term.
[[nodiscard]] constexpr bool has_wake_terms(const Coefficients& c) noexcept {
  for (const auto& w : kWakeCoefficientInfo) {
    if (c.*w.member != 0.0) return true;
  }
  return false;
}

// Hull cross-sections: stations along the body x axis (aft to fore), with the section
// height h and breadth b (each section an ellipse h x b centred on the body x axis).
inline constexpr size_t kMaxStations = 64;

struct Stations {
  size_t count = 0;
  std::array<double, kMaxStations> x_m{};
  std::array<double, kMaxStations> h_m{};
  std::array<double, kMaxStations> b_m{};
};

// Main ballast tanks (Keel's addition: the appendices have MBT_Weight = 0).
struct Tanks {
  double fwd_capacity_n = 0.0;   // weight of water held by the flooded forward tank
  double aft_capacity_n = 0.0;
  double fwd_x_m = 0.0;          // centroid of the water in each tank (body frame)
  double aft_x_m = 0.0;
  double z_m = 0.0;
  double flood_rate_per_s = 0.0;       // level change per second with the vent open
  double blow_rate_surface_per_s = 0.0;  // level change per second blowing at zero depth
  double atmosphere_pa = 101325.0;     // surface pressure (blow slows as (p0) / (p0 + rho g z))
};

// Actuator limits and rates (Keel's addition: the appendices have no clamps,
// "add clamp values for planes, rudders and propulsors").
struct Actuators {
  double rudder_limit_rad = 0.0;
  double rudder_rate_rps = 0.0;
  double stern_planes_limit_rad = 0.0;
  double stern_planes_rate_rps = 0.0;
  double fairwater_planes_limit_rad = 0.0;
  double fairwater_planes_rate_rps = 0.0;
  double shaft_time_constant_s = 0.0;  // first-order lag of shaft rpm to the ordered rpm
  // First-order lag of each control surface behind its slew-limited servo command
  // (0: none, the surface is where the servo puts it). Integrated inside the RK4
  // sub-steps (dynamics/model.hpp), so a lag shorter than a tick is modelled as such.
  double rudder_time_constant_s = 0.0;
  double stern_planes_time_constant_s = 0.0;
  double fairwater_planes_time_constant_s = 0.0;
  // Ordered rpm for each engine order telegraph position (kernel::Eot order).
  std::array<double, 9> eot_rpm{};
};

struct VehicleParams {
  // Mass properties (appendix "Weight" and "Buoyancy" are the submerged values, with the
  // main ballast tanks flooded: "vehicle mass incl. free flood").
  double weight_n = 0.0;
  double buoyancy_n = 0.0;
  double mbt_weight_n = 0.0;  // appendix MBT_Weight (recorded; Tanks below hold Keel's values)
  double length_m = 0.0;      // L, the characteristic length of the nondimensional scaling
  double g_mps2 = 9.81;
  double rho_kgpm3 = 1000.0;
  // Inertia about the body origin, with the tanks flooded.
  double ix = 0.0, iy = 0.0, iz = 0.0, ixy = 0.0, ixz = 0.0, iyz = 0.0;
  std::array<double, 3> r_g_m{};  // x_G, y_G, z_G (tanks flooded)
  std::array<double, 3> r_b_m{};  // x_B, y_B, z_B (fully submerged)
  // Thruster arms (THRUSTERS = FALSE in both appendices: no thruster terms are applied).
  double x_bow_vertical_m = 0.0, x_stern_vertical_m = 0.0;
  double x_bow_lateral_m = 0.0, x_stern_lateral_m = 0.0;
  double y_port_propeller_m = 0.0, y_stbd_propeller_m = 0.0;
  double x_rb_m = 0.0, x_rs_m = 0.0;  // rudder positions (used only in the appendix arithmetic)
  double hull_height_m = 0.0;         // H (recorded; the station table defines the hull)
  double speed_per_rpm_mps = 0.0;
  double max_rpm = 0.0;
  // Healey & Lienard's propeller-wake factor (reference §2.5), used only when the set has
  // wake terms (has_wake_terms): C_t1, the propeller's thrust loading at the
  // self-propulsion point ("0.008 L^2 / 2" for the NPS AUV II, L in m). With
  // eta = s n / u (s = speed_per_rpm: eta = 1 where the shaft drives the boat at u),
  // C_t = C_t1 eta|eta| and
  //   epsilon = -1 + sgn(n)/sgn(u) (sqrt(C_t + 1) - 1) / (sqrt(C_t1 + 1) - 1),
  // 0 at the self-propulsion point. 0 here: no wake terms (the loader refuses wake
  // coefficients without a C_t1 > 0).
  double wake_ct1 = 0.0;
  Coefficients c;
  Stations stations;
  Tanks tanks;
  Actuators actuators;
  double max_step_s = 0.025;  // RK4 sub-step bound
  // Wave-radiation damping of the hull where it pierces the surface (Keel's addition: the
  // deep-water coefficients have none), as a fraction of critical heave damping.
  double surface_damping_ratio = 0.0;
};

}  // namespace keel::dynamics
