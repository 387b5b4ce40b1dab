// The periscope: mast, optics, what the head can see, marks and the stadimeter.
// A plain library (no component): kernel/sensors/sensors.hpp steps it every tick.
//
// Mast: the mast moves toward the ordered position (`periscope` raise/lower) at
// 1 / travel_time_s of its travel per second of simulated time; the head sees only when the
// mast is fully raised. Head height above the sea = head_height_m - (own depth +
// keel_below_axis_m) - eta, eta the wave elevation at the own ship now (dynamics/waves.hpp:
// a head washed under by a wave sees nothing). Raised (or moving) faster than
// max_speed_raised: the too-fast alarm.
//
// Optics: `periscope_azimuth_deg` is relative to the bow (true = heading + relative),
// `periscope_elevation_deg` above the horizontal, `periscope_zoom` low (1.5x) or high (6x)
// with the fields of view of the vehicle file.
//
// A contact is visible when (in this order of refusal reasons):
//   the mast is fully raised                                    (periscope.mast_not_raised)
//   the head is above the local sea surface                     (periscope.head_under)
//   it is inside the field of view (angular distance of the
//     contact's masthead from the crosshair <= fov / 2)         (periscope.outside_fov)
//   its masthead stands above the sea surface at the contact
//     (submerged contacts; small ones in a high sea)            (periscope.hidden_by_sea)
//   range <= optical horizon 3.57 (sqrt h1 + sqrt h2) km, h1 the head, h2 the masthead
//     height above the sea in metres (Bowditch, American Practical Navigator, table 12:
//     distance of the horizon 1.17 sqrt(h ft) nmi); both heights above the local surface
//                                                               (periscope.beyond_horizon)
//   range <= the configured visibility                          (periscope.beyond_visibility)
//
// Mark (the `periscope_mark` event): of the visible contacts inside the field of view, the
// one nearest the crosshair. Its bearing = true bearing + N(0, bearing_sigma_1x / power);
// its range from the stadimeter: the subtended angle of the masthead alpha = atan(H / R)
// read with error N(0, stadimeter_sigma_1x / power), range = H_set / tan(alpha_read), where
// H_set is the OOD's `stadimeter_height_m` (0: the type table's masthead height). The range
// error grows with range (sigma_R = R^2 sigma_alpha / H) and shrinks with magnification.
// No visible contact in the field: the mark is refused with the reason of the contact
// nearest the crosshair (or outside_fov when the field is empty), counted.
#pragma once

#include <cstdint>

#include "dynamics/waves.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/ownship.hpp"
#include "kernel/sensors/contacts.hpp"
#include "kernel/sensors/observation.hpp"
#include "kernel/sensors/rng.hpp"
#include "kernel/sensors/sensors_config.hpp"
#include "kernel/state_hash.hpp"

namespace keel::kernel::sensors {

enum class Sight : uint8_t {
  kVisible = 0,
  kMastNotRaised,
  kHeadUnder,
  kOutsideFov,
  kHiddenBySea,
  kBeyondHorizon,
  kBeyondVisibility,
  kCount
};
inline constexpr size_t kSightCount = static_cast<size_t>(Sight::kCount);
// Refusal reason names (Rejections), Sight order; [0] unused.
inline constexpr std::array<std::string_view, kSightCount> kSightReasons{
    "", "periscope.mast_not_raised", "periscope.head_under", "periscope.outside_fov",
    "periscope.hidden_by_sea", "periscope.beyond_horizon", "periscope.beyond_visibility"};

enum class Mast : uint8_t { kLowered = 0, kRaising = 1, kRaised = 2, kLowering = 3 };

enum PeriscopeAlarm : uint32_t {
  kAlarmMastTooFast = 1u << 0,  // mast up (or moving) above max_speed_raised
  kAlarmHeadUnder = 1u << 1,    // the mast is raised but the head is under the sea
};

// Optical horizon distance (m) for heights above the sea h1, h2 (m); 0 for a height <= 0.
[[nodiscard]] double optical_horizon_m(double h1_m, double h2_m) noexcept;

// One look at one contact from the head.
struct Look {
  Sight sight = Sight::kVisible;
  double range_m = 0;         // horizontal
  double bearing_rad = 0;     // true
  double elevation_rad = 0;   // of the masthead from the head
  double offset_rad = 0;      // angular distance from the crosshair
  double masthead_m = 0;      // masthead height above the sea (true)
};

struct MarkResult {
  Sight sight = Sight::kOutsideFov;  // kVisible: `obs` is a mark
  Observation obs{};
  uint64_t contact = 0;  // the contact considered (0 when the field was empty)
};

class Periscope {
 public:
  Periscope(const SensorsConfig& cfg, const dynamics::WaveField& waves) noexcept
      : cfg_(cfg), p_(cfg.periscope), waves_(waves) {}

  // Moves the mast and optics toward the controls (dt of simulated time; t_s now).
  void step(const ControlState& controls, const OwnShip& own, double dt_s, double t_s) noexcept;

  [[nodiscard]] Look look(const Contact& c, const OwnShip& own) const noexcept;
  // A mark now: the nearest visible contact to the crosshair.
  [[nodiscard]] MarkResult mark(const kernel::ContactList& contacts, const OwnShip& own, double stadimeter_height_m,
                                int64_t t_ns, Rng& rng) const noexcept;

  [[nodiscard]] Mast mast() const noexcept { return mast_; }
  [[nodiscard]] double mast_position() const noexcept { return position_; }
  [[nodiscard]] bool raised() const noexcept { return mast_ == Mast::kRaised; }
  [[nodiscard]] bool zoom_high() const noexcept { return zoom_high_; }
  [[nodiscard]] double magnification() const noexcept {
    return zoom_high_ ? p_.magnification_high : p_.magnification_low;
  }
  [[nodiscard]] double fov_rad() const noexcept { return zoom_high_ ? p_.fov_high_rad : p_.fov_low_rad; }
  [[nodiscard]] double azimuth_rel_rad() const noexcept { return azimuth_rel_rad_; }
  [[nodiscard]] double azimuth_true_rad() const noexcept { return azimuth_true_rad_; }
  [[nodiscard]] double elevation_rad() const noexcept { return elevation_rad_; }
  [[nodiscard]] double head_above_sea_m() const noexcept { return head_above_sea_m_; }
  [[nodiscard]] uint32_t alarms() const noexcept { return alarms_; }
  void hash_state(StateHasher& h) const noexcept;

 private:
  [[nodiscard]] double masthead_of(const Contact& c) const noexcept;

  const SensorsConfig& cfg_;
  const PeriscopeConfig& p_;
  const dynamics::WaveField& waves_;
  double t_s_ = 0;
  Mast mast_ = Mast::kLowered;
  double position_ = 0;  // 0 lowered .. 1 raised
  bool zoom_high_ = false;
  double azimuth_rel_rad_ = 0, azimuth_true_rad_ = 0, elevation_rad_ = 0;
  double head_above_sea_m_ = 0;
  uint32_t alarms_ = 0;
};

// Angle wrapped into [0, 2 pi) and (-pi, pi].
[[nodiscard]] double wrap_2pi(double a) noexcept;
[[nodiscard]] double wrap_pi(double a) noexcept;

}  // namespace keel::kernel::sensors
