// Passive broadband sonar: detection by the passive sonar equation, bearings as trackers,
// and a bearing-time history (waterfall rows). A plain library, stepped by
// kernel/sensors/sensors.hpp.
//
//   SE = SL(type, speed) - TL(R) - (NL - DI) - DT                          (Urick, ch. 2)
//   TL = 20 log10(R / 1 m) + alpha R           spherical spreading plus absorption
//   NL = 10 log10(10^(NL_ambient(sea state)/10) + 10^(NL_self(own speed)/10)), the sea state
//   the run's ([sea], dynamics/waves.hpp)
// Figures: config/sensors/sonar.toml, each with its source. A contact with SE >= 0 is
// detected; each detected contact gives one bearing every bearing_interval_s, true bearing
// plus N(0, sigma), sigma = max(sigma_min, sigma_threshold 10^(-SE/20)) (the error shrinks
// with the signal amplitude). The first detection opens the contact's tracker.
//
// Waterfall: every waterfall_interval_s (due times on that grid: the tick at or after each
// multiple, so the mean rate is exact at any tick rate, each row within one tick) a row of kWaterfallBins levels (dB re 1 uPa) over
// true bearing 0..360 deg: the noise seen by one beam (NL - DI) with 1 dB of fluctuation,
// plus each contact's received level SL - TL through a Gaussian beam of beamwidth_rad.
// Budget: one pass over the contact list per interval (log10 and atan2 per contact), plus
// kWaterfallBins pow and log10 per row and, per contact within 20 dB of the noise (at most
// kWaterfallSources), the bins within 6 beam sigmas of it (21 of 180 at the shipped 8 deg).
// Measured (make bench, BM_SonarWaterfallRowAndHandOff): see kernel/sensors/README.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "kernel/ownship.hpp"
#include "kernel/sensors/contacts.hpp"
#include "kernel/sensors/observation.hpp"
#include "kernel/sensors/rng.hpp"
#include "kernel/sensors/sensors_config.hpp"

namespace keel::kernel::sensors {

inline constexpr size_t kWaterfallBins = 180;  // 2 degree bins, true bearing
inline constexpr size_t kWaterfallSources = 32;

inline constexpr double kWaterfallBinWidthDeg = 360.0 / static_cast<double>(kWaterfallBins);

// One row; bin b covers true bearings [b, b + 1) x kWaterfallBinWidthDeg.
struct WaterfallRow {
  uint64_t seq = 0;  // 1, 2, ... since start
  int64_t t_sample_ns = 0;
  float interval_s = 0;     // waterfall_interval_s (the row rate)
  float beamwidth_deg = 0;  // beamwidth_rad (each bin's beam, -3 dB width)
  float own_heading_deg = 0;
  float noise_db = 0;  // NL - DI of this row
  std::array<float, kWaterfallBins> level_db{};
};

// The sonar equation's terms for one contact.
struct SonarTerms {
  double source_level_db = 0, transmission_loss_db = 0, noise_db = 0, signal_excess_db = 0;
};

class Sonar {
 public:
  // `sea_state`: WMO code of the run's sea ([sea] state: ambient noise).
  Sonar(const SensorsConfig& cfg, int sea_state) noexcept : cfg_(cfg), s_(cfg.sonar), sea_state_(sea_state) {}

  [[nodiscard]] double transmission_loss_db(double range_m) const noexcept;
  [[nodiscard]] double noise_db(double own_speed_mps) const noexcept;  // NL (ambient + self)
  [[nodiscard]] double source_level_db(const ContactType& type, double speed_mps) const noexcept;
  [[nodiscard]] SonarTerms terms(const Contact& c, const OwnShip& own) const noexcept;
  // The range at which SE falls to 0 for a source level and own speed (bisection; tests, tables).
  [[nodiscard]] double detection_range_m(double source_level_db, double own_speed_mps) const noexcept;

  // One interval's bearings: appends an observation to each detected contact's tracker.
  // Returns true when this tick was a bearing tick.
  bool step(const kernel::ContactList& contacts, const OwnShip& own, int64_t t_ns, TrackerTable& trackers, Rng& rng) noexcept;
  // A waterfall row when one is due at t_ns (true), into `row`.
  bool waterfall(const kernel::ContactList& contacts, const OwnShip& own, int64_t t_ns, Rng& rng, WaterfallRow& row) noexcept;
  // The same when nobody reads the rows: when a row is due (true), the schedule, the row
  // count and `rng` advance exactly as waterfall() would move them (kWaterfallDraws draws
  // a row), without computing the levels. Row levels are not simulation state; the state
  // hash is therefore the same with a reader attached or not.
  bool skip_waterfall(int64_t t_ns, Rng& rng) noexcept;
  // Draws of Rng::next() a row takes: one normal (two draws) per bin.
  static constexpr uint64_t kWaterfallDraws = 2 * kWaterfallBins;

  [[nodiscard]] uint64_t bearings() const noexcept { return bearings_; }
  [[nodiscard]] uint64_t detected() const noexcept { return detected_; }  // contacts held in the last interval
  void hash_state(StateHasher& h) const noexcept {
    h.i64(next_bearing_ns_);
    h.i64(next_row_ns_);
    h.u64(bearings_);
    h.u64(detected_);
    h.u64(rows_);
  }

 private:
  bool row_due(int64_t t_ns) noexcept;

  const SensorsConfig& cfg_;
  const SonarConfig& s_;
  int sea_state_;
  int64_t next_bearing_ns_ = 0;
  int64_t next_row_ns_ = 0;
  uint64_t bearings_ = 0, detected_ = 0, rows_ = 0;
};

}  // namespace keel::kernel::sensors
