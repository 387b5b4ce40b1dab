// DIS dead reckoning, algorithms 1-9 (IEEE 1278.1 Annex E; SISO-REF-010 UID 44), in double
// precision, allocation-free. Used twice: for every remote entity each tick, and by the
// own-ship sender for the copy of its own state that other simulators hold (the threshold
// test). Formulas: ../shared/reference/dis.md §4.1, with R1's +Omega sign (the closed-form
// circle test in tests/net/dis_dead_reckoning_test.cpp settles it).
//
//   1 static            P = P0,                              R = R0
//   2 DRM(F,P,W)        P = P0 + V t,                        R = R0
//   3 DRM(R,P,W)        P = P0 + V t,                        R = R0 exp(W t)
//   4 DRM(R,V,W)        P = P0 + V t + A t^2/2,              R = R0 exp(W t)
//   5 DRM(F,V,W)        P = P0 + V t + A t^2/2,              R = R0
//   6 DRM(F,P,B)        P = P0 + R0 R1 v_b,                  R = R0
//   7 DRM(R,P,B)        P = P0 + R0 R1 v_b,                  R = R0 exp(W t)
//   8 DRM(R,V,B)        P = P0 + R0 (R1 v_b + R2 a_b),       R = R0 exp(W t)
//   9 DRM(F,V,B)        P = P0 + R0 (R1 v_b + R2 a_b),       R = R0
// R is body -> ECEF (R0 from the PDU's psi, theta, phi), W = skew(body angular velocity),
// R1 = int_0^t exp(W s) ds, R2 = int_0^t s exp(W s) ds. Algorithm 0 (other) and unknown
// numbers are held static. Near |w| t = 0 the series forms keep full precision.
#pragma once

#include <cstdint>

#include "dynamics/frames.hpp"
#include "net/dis/pdu.hpp"

namespace keel::net::dis {

using dynamics::Mat3;
using dynamics::Vec3;

struct DrState {
  uint8_t algorithm = 1;
  Vec3 p0_ecef_m{0, 0, 0};
  Vec3 v0_mps{0, 0, 0};  // world (ECEF) for 1-5, body for 6-9
  Vec3 a0_mps2{0, 0, 0};  // world for 4-5, body for 8-9
  Vec3 w_body_rps{0, 0, 0};
  Mat3 r0_ecef_from_body = Mat3::Identity();
};

// Builds the DR state a receiver holds from an Entity State PDU (float fields widened).
[[nodiscard]] DrState dr_state_from(const EntityState& es) noexcept;

[[nodiscard]] bool dr_rotates(uint8_t algorithm) noexcept;  // 3, 4, 7, 8
[[nodiscard]] bool dr_body_axes(uint8_t algorithm) noexcept;  // 6..9

// exp(W t) for body rates w: rotation of the body over t (Rodrigues, series near 0).
[[nodiscard]] Mat3 body_rotation(const Vec3& w_body_rps, double t_s) noexcept;

// Position and orientation at t_s after the state's time.
void dead_reckon(const DrState& s, double t_s, Vec3& pos_ecef_m, Mat3& r_ecef_from_body) noexcept;
[[nodiscard]] Vec3 dead_reckon_position(const DrState& s, double t_s) noexcept;

// Per-update precomputation for the per-tick path (the remote entity table): everything
// that does not depend on t, so a tick costs one sin/cos and a few vector FMAs per entity.
struct DrCache {
  double w_norm = 0;
  Mat3 r0_w = Mat3::Zero(), r0_w2 = Mat3::Zero();  // R0 W, R0 W^2
  Vec3 v{0, 0, 0}, a{0, 0, 0};                      // world terms (1-5)
  Vec3 r0v{0, 0, 0}, r0wv{0, 0, 0}, r0wwv{0, 0, 0};  // R0 v_b, R0 (w x v_b), R0 (w x (w x v_b))
  Vec3 r0a{0, 0, 0}, r0wa{0, 0, 0}, r0wwa{0, 0, 0};
};
[[nodiscard]] DrCache make_cache(const DrState& s) noexcept;
// Same results as dead_reckon() (to rounding), from the cache.
void dead_reckon(const DrState& s, const DrCache& c, double t_s, Vec3& pos_ecef_m, Mat3& r_ecef_from_body) noexcept;
// The position alone (the same bits as dead_reckon()'s pos_ecef_m, without the attitude).
[[nodiscard]] Vec3 dead_reckon_position(const DrState& s, const DrCache& c, double t_s) noexcept;
// The orientation part of the cached dead_reckon() alone, from the terms it uses (bit for
// bit the same): r0 for the non-rotating algorithms, else r0 + e1(t) R0 W + e2(t) R0 W^2.
// The DDS bridge copies these terms on the kernel thread and calls this on its own thread.
[[nodiscard]] Mat3 dead_reckon_orientation(uint8_t algorithm, const Mat3& r0_ecef_from_body, const Mat3& r0_w,
                                           const Mat3& r0_w2, double w_norm, double t_s) noexcept;

// Rotation angle (rad) between two attitudes: the IEEE 1278.1-2012 E.7.5 orientation test.
[[nodiscard]] double rotation_angle(const Mat3& a, const Mat3& b) noexcept;

}  // namespace keel::net::dis
