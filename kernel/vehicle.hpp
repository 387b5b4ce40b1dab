// The own-ship vehicle: the kernel component that drives dynamics::Model.
//
// Rate: every tick (10..1000 Hz). Budget: ceil(dt / max_step) RK4 steps of the model
// (about 1 us each for the SSN, make bench), plus one hydrostatics evaluation.
// Inputs:
//  - kernel::ControlState (read in actuate; written by the crew arbiter in arbitrate):
//    rudder_deg (> 0 right rudder), stern_planes_deg and fairwater_planes_deg (> 0 dive),
//    rpm, eot (mapped to rpm by the vehicle file's [actuators] eot_rpm; whichever of rpm
//    and eot changed last is the order), mbt_vent_fwd, mbt_vent_aft, blow.
// Outputs:
//  - kernel::OwnShip, written at the end of the step phase: NED position about the
//    configured origin, geodetic and ECEF (WGS-84, dynamics/frames.hpp; alt = -depth),
//    attitude, body and NED velocities, NED acceleration, rates, actuator positions, tank
//    levels, buoyancy and weight, surfaced and fault flags.
//  - Status figures: depth (m), heading (deg), speed (kn).
// Sea: with a wave field (dynamics/waves.hpp, [sea] in the run configuration) the hull's
// buoyancy, its centre and the free-surface damping are taken against the local wave
// surface over every station, sampled once per tick at mid-tick: a surfaced or broaching
// boat heaves and pitches in the waves. Calm (sea state 0, or no field): exactly as before.
// Requirements: actuators move toward their orders at their rates and never beyond their
// limits; tanks flood and blow; a non-finite or runaway model state is caught: the vehicle
// enters the fault state (held, OwnShip.fault), the alarm is raised once
// (rejections "vehicle.non_finite_state"), and the kernel keeps ticking.
// Run phase: no allocation, no blocking, no exceptions, no text.
#pragma once

#include <cstdint>

#include "dynamics/frames.hpp"
#include "dynamics/model.hpp"
#include "kernel/component.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/ownship.hpp"
#include "kernel/rejections.hpp"

namespace keel::kernel {

struct VehicleInitial {
  double north_m = 0, east_m = 0, depth_m = 0;
  double roll_deg = 0, pitch_deg = 0, heading_deg = 0;
  double speed_mps = 0;  // surge u
  double rpm = 0;        // shaft (and ordered) rpm
  double mbt_fwd_level = 1, mbt_aft_level = 1;  // 0 empty .. 1 flooded
};

class Vehicle final : public Component {
 public:
  // Configure phase. `controls` is read every tick, `own` written every tick.
  Vehicle(const dynamics::VehicleParams& params, const VehicleInitial& initial,
          const dynamics::NedOrigin& origin, const ControlState& controls, OwnShip& own,
          Rejections& rejections, const dynamics::WaveField* waves = nullptr);

  [[nodiscard]] std::string_view name() const noexcept override { return "vehicle"; }
  // kFault v1 kNonFiniteState (a scenario's [[faults]] inject = "non_finite_state"): a NaN
  // is written into the body velocity before this tick's step, so the step's guard must
  // catch it (fault injection; logged like every input, so replays inject it too).
  void on_input(const InputView& in, const TickContext& ctx) noexcept override;
  void actuate(const TickContext& ctx) noexcept override;
  void step(const TickContext& ctx) noexcept override;
  void hash_state(StateHasher& h) const noexcept override;
  void status(StatusFigures& out) const noexcept override;

  [[nodiscard]] const dynamics::State& state() const noexcept { return state_; }
  [[nodiscard]] const dynamics::Model& model() const noexcept { return model_; }
  [[nodiscard]] bool fault() const noexcept { return fault_; }
  [[nodiscard]] uint64_t fault_events() const noexcept { return fault_events_; }
  [[nodiscard]] double ordered_rpm() const noexcept { return ordered_rpm_; }

 private:
  void publish(const TickContext& ctx) noexcept;

  dynamics::Model model_;
  dynamics::State state_;
  dynamics::NedOrigin origin_;
  const ControlState& controls_;
  OwnShip& own_;
  Rejections& rejections_;
  ReasonId fault_reason_;
  dynamics::Orders orders_;
  double last_eot_ = 0, last_rpm_field_ = 0, ordered_rpm_ = 0;
  Eigen::Vector3d last_vel_ned_ = Eigen::Vector3d::Zero();
  bool fault_ = false;
  bool inject_non_finite_ = false;
  uint64_t fault_events_ = 0;
};

}  // namespace keel::kernel
