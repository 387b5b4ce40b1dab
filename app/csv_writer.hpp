// The batch CSV output: one row of own-ship state per output interval.
//
// A kernel component sampling kernel::OwnShip in the emit phase into a fixed ring of binary
// rows; a writer thread (started at freeze) formats them into the file, so the kernel
// thread never formats text. Batch mode only: when the ring is full the kernel thread
// yields until the writer has made room (simulated time: no deadline, results unchanged),
// so no row is ever dropped; the waits are counted.
//
// Columns (header row first): t_s, north_m, east_m, depth_m, roll_deg, pitch_deg,
// heading_deg, u_mps, v_mps, w_mps, p_dps, q_dps, r_dps, rudder_deg, stern_planes_deg,
// fairwater_planes_deg, rpm, mbt_fwd_level, mbt_aft_level, buoyancy_n, weight_n,
// speed_mps, lat_deg, lon_deg, surfaced, fault.
//
// Forces (keel batch --forces; off by default, and the default CSV is as without them):
// 48 more columns after `fault`, the right-hand side of the equations of motion at the
// row's state (dynamics::Model::force_parts), body axes, N and N m:
//   X_N, Y_N, Z_N, K_Nm, M_Nm, N_Nm                           the total (sum of the parts)
//   X_<part>_N ... N_<part>_Nm for each part, in this order:
//     hull        hydrodynamic coefficient terms of the hull, the resistance C_d0 u|u| included
//     rigid_body  rigid-body Coriolis and centripetal terms
//     cross_flow  cross-flow drag
//     control     control surfaces (and Healey's propeller-wake terms)
//     propulsion  shaft thrust (and differential-rpm yaw)
//     restoring   weight and buoyancy
//     surface     wave-radiation damping where the hull pierces the surface
// The parts are computed in the emit phase (Eigen fixed-size, no allocation) into a second
// ring; the writer thread formats them (%.10g).
#pragma once

#include <array>
#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "app/output_schedule.hpp"
#include "kernel/component.hpp"
#include "kernel/ownship.hpp"
#include "kernel/spsc_ring.hpp"
#include "kernel/vehicle.hpp"

namespace keel::app {

class CsvWriter final : public kernel::Component {
 public:
  static constexpr const char* kHeader =
      "t_s,north_m,east_m,depth_m,roll_deg,pitch_deg,heading_deg,u_mps,v_mps,w_mps,p_dps,q_dps,r_dps,"
      "rudder_deg,stern_planes_deg,fairwater_planes_deg,rpm,mbt_fwd_level,mbt_aft_level,buoyancy_n,"
      "weight_n,speed_mps,lat_deg,lon_deg,surfaced,fault";
  static constexpr size_t kForceColumns = 48;  // 6 totals + 7 parts x 6
  // The force columns' header (after kHeader and a comma when --forces).
  static std::string forces_header();
  // Opens `path` (configure phase); nullptr and `error` when it cannot. With `forces`, the
  // rows carry that vehicle's force columns.
  static std::unique_ptr<CsvWriter> open(const std::string& path, const kernel::OwnShip& own,
                                         int64_t interval_ns, std::string& error,
                                         const kernel::Vehicle* forces = nullptr);
  ~CsvWriter() override;

  [[nodiscard]] std::string_view name() const noexcept override { return "csv"; }
  void freeze() override;
  void emit(const kernel::TickContext& ctx) noexcept override;
  // Drains the ring, joins the writer, closes the file. False and `error` on a write error.
  bool close(std::string& error);
  [[nodiscard]] uint64_t rows() const noexcept { return rows_; }
  [[nodiscard]] uint64_t waits() const noexcept { return waits_; }

 private:
  CsvWriter(std::FILE* f, const kernel::OwnShip& own, int64_t interval_ns)
      : f_(f), own_(own), schedule_(interval_ns) {}
  using ForceRow = std::array<double, kForceColumns>;
  void push(const kernel::OwnShip& o) noexcept;
  void run();
  std::FILE* f_;
  const kernel::OwnShip& own_;
  OutputSchedule schedule_;
  kernel::SpscRing<kernel::OwnShip, 4096> ring_;
  const kernel::Vehicle* forces_ = nullptr;
  std::unique_ptr<kernel::SpscRing<ForceRow, 4096>> force_ring_;  // with forces_ only
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<bool> write_error_{false};
  uint64_t rows_ = 0;
  uint64_t waits_ = 0;
};

}  // namespace keel::app
