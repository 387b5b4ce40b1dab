// Validated sensor configuration, plain data (SI units). Read at configure by config/
// (config/sensors_loader.hpp: the vehicle file's [periscope], config/sensors/sonar.toml)
// and app/ (the run's [sensors] section); the kernel reads no files.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "kernel/sensors/contacts.hpp"

namespace keel::kernel::sensors {

inline constexpr size_t kMaxContactTypes = 32;
inline constexpr size_t kMaxTablePoints = 8;
inline constexpr int kMaxSeaState = 9;  // WMO sea state code 0..9 (dynamics::kMaxSeaState)

// A piecewise-linear table y(x) (x increasing), clamped at both ends.
struct Table1D {
  std::array<double, kMaxTablePoints> x{};
  std::array<double, kMaxTablePoints> y{};
  size_t n = 0;
  [[nodiscard]] double at(double v) const noexcept {
    if (n == 0) return 0.0;
    if (v <= x[0]) return y[0];
    for (size_t i = 1; i < n; ++i) {
      if (v <= x[i]) {
        const double f = (v - x[i - 1]) / (x[i] - x[i - 1]);
        return y[i - 1] + f * (y[i] - y[i - 1]);
      }
    }
    return y[n - 1];
  }
};

// The periscope mast ([periscope] in the vehicle file).
struct PeriscopeConfig {
  bool present = false;
  double travel_time_s = 8.0;        // fully lowered -> fully raised (and back)
  double head_height_m = 21.0;       // the head, fully raised, above the keel
  double keel_below_axis_m = 4.9;    // keel below the body axis (own-ship depth is the axis')
  double periscope_depth_m = 14.0;   // own-ship depth for periscope work (head clear of the sea)
  double fov_low_rad = 0.0, fov_high_rad = 0.0;  // full fields of view at the two powers
  double magnification_low = 1.5, magnification_high = 6.0;
  double max_speed_raised_mps = 5.1;   // faster with the mast up: alarm
  double bearing_sigma_1x_rad = 0.0;   // crosshair alignment error at 1x (divided by power)
  double stadimeter_sigma_1x_rad = 0.0;  // stadimeter angle reading error at 1x (divided by power)
};

// What the sensors know of a contact type (a row of the type table in sonar.toml).
struct ContactTypeInfo {
  ContactType match{};       // 0 fields are wildcards, except kind (always compared)
  uint8_t match_fields = 0;  // how many leading fields must match (kind..specific: 1..6)
  std::array<char, 24> name{};
  double masthead_height_m = 0;   // waterline to masthead (stadimeter, optical horizon)
  Table1D source_level_db;        // band source level dB re 1 uPa at 1 m vs speed (m/s)
};

struct SonarConfig {
  bool present = false;
  double absorption_db_per_m = 0;                   // broadband absorption (Thorp at the band centre)
  std::array<double, kMaxSeaState + 1> ambient_db{};  // ambient noise spectrum level by sea state
  Table1D self_noise_db;                            // own-ship self noise spectrum level vs speed (m/s)
  double directivity_index_db = 0;
  double detection_threshold_db = 0;
  double bearing_sigma_rad = 0;        // per bearing at the detection threshold
  double bearing_sigma_min_rad = 0;    // floor at high signal excess
  double bearing_interval_s = 1.0;     // one bearing per tracker every interval
  double max_range_m = 100'000;        // contacts beyond are not evaluated
  double waterfall_interval_s = 1.0;   // one waterfall row every interval
  double beamwidth_rad = 0.1;          // main-lobe width for the waterfall rows
};

// The air and the errors ([sensors] in the run configuration). The sea itself (its state
// and waves) is the run's wave field (dynamics/waves.hpp, [sea]).
struct Environment {
  double visibility_m = 20'000;
  uint64_t seed = 1;  // observation errors (deterministic, part of the state)
};

struct TmaConfig {
  double solve_interval_s = 5.0;  // a new solution every interval per tracker
  size_t min_observations = 30;
  double min_span_s = 120.0;      // observations must span this much time
};

struct SensorsConfig {
  PeriscopeConfig periscope;
  SonarConfig sonar;
  Environment environment;
  TmaConfig tma;
  std::array<ContactTypeInfo, kMaxContactTypes> types{};
  size_t type_count = 0;
  double default_masthead_height_m = 20.0;  // a contact matching no type
};

// The best-matching row for a type (most matching leading fields); nullptr when none.
[[nodiscard]] const ContactTypeInfo* find_type(const SensorsConfig& cfg, const ContactType& t) noexcept;

}  // namespace keel::kernel::sensors
