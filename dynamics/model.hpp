// The NPS AUV six-degree-of-freedom model (Healey & Lienard 1993, Brutzman 1994) as used
// by the thesis, with the corrections of ../shared/reference/hydrodynamics.md §2.10.
//
// Pure maths: parameters in (dynamics/params.hpp, SI), state derivative and fixed-step
// integration out. No I/O, no time source, no allocation, no exceptions after
// construction; Eigen fixed-size types only.
//
// Frames: body x forward, y starboard, z down, origin at the hull axis mid-body (the
// appendices' body origin); world North-East-Down with z = depth of the body origin.
// Attitude is a unit quaternion (body -> NED), so pitch through +-90 deg is regular.
//
// Control-surface convention (operator fields, kernel/control_fields.hpp):
//   rudder_rad > 0           right rudder: the bow swings to starboard (heading increases).
//                            Brutzman's delta_r > 0 turns to port, so delta_rs = -rudder,
//                            delta_rb = +rudder (his bow/stern split, §2.1).
//   stern_planes_rad > 0     dive: delta_s = +stern_planes (nose-down moment).
//   fairwater_planes_rad > 0 dive: delta_b = -fairwater_planes (Brutzman's delta_b = -planes).
#pragma once

#include <Eigen/Dense>

#include "dynamics/params.hpp"
#include "dynamics/waves.hpp"

namespace keel::dynamics {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

struct State {
  Vec3 pos_ned_m = Vec3::Zero();                           // north, east, depth
  Eigen::Quaterniond q_ned_body = Eigen::Quaterniond::Identity();
  Vec6 nu = Vec6::Zero();                                  // u v w [m/s], p q r [rad/s]
  double mbt_fwd_level = 1.0;  // 0 empty .. 1 flooded
  double mbt_aft_level = 1.0;
  // Actuator positions (never beyond their limits).
  double rudder_rad = 0.0;
  double stern_planes_rad = 0.0;
  double fairwater_planes_rad = 0.0;
  // Servo commands: the order slewed at the surface's rate. A surface with a time constant
  // follows its servo command with a first-order lag; one without is at it.
  double rudder_servo_rad = 0.0;
  double stern_planes_servo_rad = 0.0;
  double fairwater_planes_servo_rad = 0.0;
  double rpm = 0.0;
};

struct Orders {
  double rudder_rad = 0.0;
  double stern_planes_rad = 0.0;
  double fairwater_planes_rad = 0.0;
  double rpm = 0.0;
  bool vent_fwd = false;
  bool vent_aft = false;
  bool blow = false;
};

struct Hydrostatics {
  double buoyancy_n = 0.0;       // B' (falls as the hull emerges)
  Vec3 r_b_m = Vec3::Zero();     // centre of buoyancy of the submerged volume (body)
  double submerged_fraction = 1.0;
};

struct EulerZyx {
  double roll_rad = 0.0, pitch_rad = 0.0, heading_rad = 0.0;  // heading in [0, 2 pi)
};
[[nodiscard]] EulerZyx euler_zyx(const Eigen::Quaterniond& q) noexcept;
[[nodiscard]] Eigen::Quaterniond quat_from_euler(double roll_rad, double pitch_rad,
                                                 double heading_rad) noexcept;

// The right-hand side of the equations of motion by part (rows X Y Z K M N, N and N m):
// forces() is their sum. For validating a coefficient set (keel batch --forces).
struct ForceParts {
  Vec6 hull = Vec6::Zero();        // hydrodynamic coefficient terms of the hull, the resistance
                                   // rho/2 L^2 C_d0 u|u| included (not the control surfaces)
  Vec6 rigid_body = Vec6::Zero();  // rigid-body Coriolis and centripetal terms
  Vec6 cross_flow = Vec6::Zero();  // cross-flow drag (strip integral)
  Vec6 control = Vec6::Zero();     // control surfaces (and Healey's propeller-wake terms)
  Vec6 propulsion = Vec6::Zero();  // shaft thrust (and differential-rpm yaw)
  Vec6 restoring = Vec6::Zero();   // weight at r_G and buoyancy B' at r_B'
  Vec6 surface = Vec6::Zero();     // wave-radiation damping where the hull pierces the surface
  [[nodiscard]] Vec6 total() const noexcept {
    return hull + rigid_body + cross_flow + control + propulsion + restoring + surface;
  }
};

enum class StepStatus : int { kOk = 0, kNonFinite = 1 };

class Model {
 public:
  // Precomputes the station tables, the mass properties and M^-1 for full tanks.
  explicit Model(const VehicleParams& p);

  [[nodiscard]] const VehicleParams& params() const noexcept { return p_; }
  [[nodiscard]] const Surfaces& surfaces() const noexcept { return surf_; }

  // Mass properties for these tank levels; rebuilds M and M^-1 when they change.
  void set_tank_levels(double fwd, double aft) noexcept;
  [[nodiscard]] const Mat6& mass_matrix() const noexcept { return m_; }
  [[nodiscard]] const Mat6& mass_inverse() const noexcept { return m_inv_; }
  [[nodiscard]] double weight_n() const noexcept { return weight_n_; }
  [[nodiscard]] const Vec3& r_g_m() const noexcept { return r_g_; }
  [[nodiscard]] double hull_volume_m3() const noexcept { return v_full_; }
  [[nodiscard]] uint64_t mass_rebuilds() const noexcept { return rebuilds_; }

  // The sea surface (dynamics/waves.hpp): nullptr or a calm field is the flat sea z = 0,
  // and every result is then exactly as without waves. `waves` must outlive the model.
  void set_waves(const WaveField* waves) noexcept;
  // Samples the surface elevation and its vertical velocity over every station at the
  // station's horizontal position for state `s` and simulated time `t_s`; hydrostatics,
  // surface damping and freeboard use these until the next call (a tick holds the sea it
  // sampled at mid-tick through its RK4 sub-steps). A boat whose hull is deeper than the
  // highest possible crest (plus 5 m) skips the evaluation and sees a flat sea.
  void sample_surface(const State& s, double t_s) noexcept;
  [[nodiscard]] double surface_height_m(size_t station) const noexcept { return st_eta_[station]; }

  // Buoyancy and its centre for the body origin at `depth_m` and attitude `r_ned_body`,
  // from the submerged part of every station section (trapezoidal strip integral), under
  // the surface last sampled by sample_surface (each station's waterline at its local
  // wave height; flat when there are no waves).
  [[nodiscard]] Hydrostatics hydrostatics(double depth_m, const Mat3& r_ned_body) const noexcept;
  // Height of the highest hull point above the water (< 0: the whole hull is submerged).
  [[nodiscard]] double freeboard_m(const State& s) const noexcept;

  // Every right-hand-side term of the equations of motion (reference §2.3): rigid-body
  // Coriolis, hydrodynamic coefficients, control surfaces, propulsion, cross flow and
  // restoring forces. Rows X Y Z K M N, SI.
  [[nodiscard]] Vec6 forces(const State& s) const noexcept { return force_parts(s).total(); }
  // The same, by part (ForceParts): hull, rigid body, cross flow, control surfaces,
  // propulsion, restoring, surface damping.
  [[nodiscard]] ForceParts force_parts(const State& s) const noexcept;
  // Wave-radiation damping where the hull pierces the surface: each station cut by the
  // waterline resists the vertical velocity of its centre with c_i = 2 zeta k_i / omega_n,
  // k_i = rho g (waterline chord) dx, omega_n = sqrt(sum k_i / M_33). Zero when submerged.
  [[nodiscard]] Vec6 surface_damping(const Vec6& nu, const Mat3& r_ned_body, double depth_m) const noexcept;
  // Cross-flow drag alone (reference §2.4, consistent strip integral).
  [[nodiscard]] Vec6 cross_flow(const Vec6& nu) const noexcept;
  // epsilon(n) u of Healey & Lienard's propeller-wake factor (VehicleParams::wake_ct1,
  // reference §2.5) for surge `u_mps` and shaft speed `rpm`. Every wake term carries a
  // factor u, and epsilon u stays finite as u -> 0 where epsilon does not: for
  // |s n| <= 1000 |u| (|eta| <= 1000) it is the published epsilon times u, exactly 0 at
  // the self-propulsion point s n = u; nearer u = 0 it is the same quantity written
  // without the division, epsilon u = -u + sgn(n) (sqrt(u^2 + sgn(u) C_t1 (s n)|s n|) - |u|)
  // / (sqrt(C_t1 + 1) - 1). sgn(0) = +1 for u (MSS's sign(u + 1e-10)), 0 for n. Where
  // C_t < -1 (the shaft reversed hard against the flow, beyond actuator-disc theory) the
  // published square root is of a negative number; it is taken as 0 there. 0 for a set
  // without wake terms.
  [[nodiscard]] double wake_epsilon_u(double u_mps, double rpm) const noexcept;
  [[nodiscard]] bool wake_terms() const noexcept { return wake_; }

  // nu_dot = M^-1 forces (a real matrix-vector product).
  [[nodiscard]] Vec6 accelerations(const State& s) const noexcept { return m_inv_ * forces(s); }

  // One classical RK4 step of length h of position, attitude, body velocities and the
  // lagged control surfaces (toward their servo commands), with servo commands, rpm and
  // tank levels held. Normalises the quaternion.
  void rk4_step(State& s, double h_s) const noexcept;

  // A kernel tick: tanks (vents, blow), mass rebuild, then ceil(dt / max_step) RK4
  // sub-steps. Actuators are moved separately (actuate()). On a non-finite or runaway
  // result the state is restored to its value before the tick, velocities are zeroed,
  // and kNonFinite is returned.
  [[nodiscard]] StepStatus advance(State& s, double dt_s) noexcept;
  // Servo commands slew toward their (clamped) orders (a surface without a time constant
  // is moved with its servo); rpm follows a first-order lag.
  void actuate(State& s, const Orders& o, double dt_s) const noexcept;
  // Tank levels: vents flood, the blow empties (slower at depth). Returns true on change.
  bool update_tanks(State& s, const Orders& o, double dt_s) const noexcept;
  [[nodiscard]] int substeps(double dt_s) const noexcept;

 private:
  // Integrated state: position (3), quaternion (4), body velocities (6), surfaces (3).
  using VecX = Eigen::Matrix<double, 16, 1>;
  [[nodiscard]] VecX derivative(const VecX& x, const State& held) const noexcept;
  [[nodiscard]] ForceParts parts_at(const Vec6& nu, const Mat3& r, double depth_m,
                                    const State& held) const noexcept;
  void rebuild_mass() noexcept;

  VehicleParams p_;
  Surfaces surf_;
  // Derived scaling.
  double l2_ = 0, l3_ = 0, l4_ = 0, l5_ = 0;  // rho/2 L^n
  // Propeller-wake terms (has_wake_terms and C_t1 > 0), and sqrt(C_t1 + 1) - 1.
  bool wake_ = false;
  double wake_d_ = 0;
  // Station tables.
  size_t n_st_ = 0;
  std::array<double, kMaxStations> st_x_{}, st_w_{}, st_hh_{}, st_hb_{}, st_area_{};
  std::array<double, kMaxStations> cf_y_{}, cf_z_{};  // rho/2 C_d h w, rho/2 C_d b w
  double v_full_ = 0, x_full_ = 0, r_max_ = 0, x_min_ = 0, x_max_ = 0;
  // Mass properties (dry + tank water).
  double dry_weight_n_ = 0;
  Vec3 dry_r_g_ = Vec3::Zero();
  Mat3 dry_inertia_ = Mat3::Zero();  // I_g matrix about the origin, signs included
  Mat6 m_added_ = Mat6::Zero();
  double fwd_level_ = -1, aft_level_ = -1;
  double weight_n_ = 0, mass_kg_ = 0;
  Vec3 r_g_ = Vec3::Zero();
  Mat3 inertia_ = Mat3::Zero();
  Mat6 m_ = Mat6::Zero(), m_inv_ = Mat6::Zero();
  uint64_t rebuilds_ = 0;
  // Sea surface over each station (up, m) and its rate (m/s); zero for a flat sea.
  const WaveField* waves_ = nullptr;
  std::array<double, kMaxStations> st_eta_{}, st_eta_t_{};
  double eta_bound_ = 0;  // max |eta| the fast paths must allow for (0: flat)
};

}  // namespace keel::dynamics
