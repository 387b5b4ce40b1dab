#include "kernel/sensors/sonar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kernel/sensors/periscope.hpp"  // wrap_2pi, wrap_pi

namespace keel::kernel::sensors {

namespace {
constexpr double kPi = std::numbers::pi;
double power_sum_db(double a_db, double b_db) noexcept {
  return 10.0 * std::log10(std::pow(10.0, a_db / 10.0) + std::pow(10.0, b_db / 10.0));
}
int64_t interval_ns(double s) noexcept { return std::max<int64_t>(1, static_cast<int64_t>(std::llround(s * 1e9))); }
}  // namespace

double Sonar::transmission_loss_db(double range_m) const noexcept {
  const double r = std::max(range_m, 1.0);
  return 20.0 * std::log10(r) + s_.absorption_db_per_m * r;
}

double Sonar::noise_db(double own_speed_mps) const noexcept {
  const int ss = std::clamp(sea_state_, 0, kMaxSeaState);
  return power_sum_db(s_.ambient_db[static_cast<size_t>(ss)], s_.self_noise_db.at(std::fabs(own_speed_mps)));
}

double Sonar::source_level_db(const ContactType& type, double speed_mps) const noexcept {
  const ContactTypeInfo* t = find_type(cfg_, type);
  if (t == nullptr || t->source_level_db.n == 0) return 0.0;  // unknown and silent
  return t->source_level_db.at(speed_mps);
}

SonarTerms Sonar::terms(const Contact& c, const OwnShip& own) const noexcept {
  SonarTerms t;
  const double range = std::hypot(c.pos_ned_m[0] - own.pos_ned_m[0], c.pos_ned_m[1] - own.pos_ned_m[1],
                                   c.pos_ned_m[2] - own.pos_ned_m[2]);
  t.source_level_db = source_level_db(type_of(c), std::hypot(c.vel_ned_mps[0], c.vel_ned_mps[1]));
  t.transmission_loss_db = transmission_loss_db(range);
  t.noise_db = noise_db(own.speed_mps);
  t.signal_excess_db =
      t.source_level_db - t.transmission_loss_db - (t.noise_db - s_.directivity_index_db) - s_.detection_threshold_db;
  return t;
}

double Sonar::detection_range_m(double source_level_db, double own_speed_mps) const noexcept {
  const double budget = source_level_db - (noise_db(own_speed_mps) - s_.directivity_index_db) - s_.detection_threshold_db;
  double lo = 1.0, hi = 1e7;
  if (transmission_loss_db(lo) > budget) return 0.0;
  for (int i = 0; i < 200 && hi - lo > 1e-3; ++i) {
    const double mid = 0.5 * (lo + hi);
    (transmission_loss_db(mid) <= budget ? lo : hi) = mid;
  }
  return lo;
}

bool Sonar::step(const kernel::ContactList& contacts, const OwnShip& own, int64_t t_ns, TrackerTable& trackers,
                 Rng& rng) noexcept {
  if (!s_.present || t_ns < next_bearing_ns_) return false;
  // Due times on the interval's own grid, as the waterfall's rows: t_ns + interval drifted
  // late by up to a tick per bearing where the tick does not divide the interval (60 Hz:
  // 0.984 bearings a second instead of 1); after a gap (a freeze) the grid restarts here.
  const int64_t iv = interval_ns(s_.bearing_interval_s);
  next_bearing_ns_ = next_bearing_ns_ + iv > t_ns ? next_bearing_ns_ + iv : t_ns + iv;
  uint64_t held = 0;
  const size_t n = contacts.contact_count();
  Contact c;
  for (size_t i = 0; i < n; ++i) {
    if (!contacts.contact(i, c)) continue;
    const double dn = c.pos_ned_m[0] - own.pos_ned_m[0], de = c.pos_ned_m[1] - own.pos_ned_m[1];
    if (std::hypot(dn, de) > s_.max_range_m) continue;
    const SonarTerms st = terms(c, own);
    Tracker* existing = nullptr;
    if (st.signal_excess_db < 0) {
      if (const Tracker* t = trackers.find_contact(id_of(c))) {
        existing = trackers.number(t->number);
        existing->held = false;
        existing->signal_excess_db = st.signal_excess_db;
      }
      continue;
    }
    Tracker* t = trackers.for_contact(id_of(c), t_ns);
    if (t == nullptr) continue;  // every tracker taken (counted by the table)
    ++held;
    t->held = true;
    t->signal_excess_db = st.signal_excess_db;
    Observation o;
    o.t_ns = t_ns;
    o.source = Source::kSonar;
    o.contact = id_of(c);
    o.own_north_m = own.pos_ned_m[0];
    o.own_east_m = own.pos_ned_m[1];
    o.bearing_sigma_rad = std::max(s_.bearing_sigma_min_rad, s_.bearing_sigma_rad * std::pow(10.0, -st.signal_excess_db / 20.0));
    o.bearing_rad = wrap_2pi(std::atan2(de, dn) + o.bearing_sigma_rad * rng.normal());
    trackers.append(*t, o);
    ++bearings_;
  }
  detected_ = held;
  return true;
}

bool Sonar::row_due(int64_t t_ns) noexcept {
  if (!s_.present || t_ns < next_row_ns_) return false;
  // Due times on the interval's own grid (not this tick + interval), so the row rate is the
  // configured one whatever the tick rate; after a gap (late start), the next row one
  // interval on, never a burst.
  const int64_t iv = interval_ns(s_.waterfall_interval_s);
  next_row_ns_ = next_row_ns_ + iv > t_ns ? next_row_ns_ + iv : t_ns + iv;
  ++rows_;
  return true;
}

bool Sonar::skip_waterfall(int64_t t_ns, Rng& rng) noexcept {
  if (!row_due(t_ns)) return false;
  rng.discard(kWaterfallDraws);
  return true;
}

bool Sonar::waterfall(const kernel::ContactList& contacts, const OwnShip& own, int64_t t_ns, Rng& rng,
                      WaterfallRow& row) noexcept {
  if (!row_due(t_ns)) return false;
  const double floor_db = noise_db(own.speed_mps) - s_.directivity_index_db;
  struct Src {
    double bearing_rad, power;  // received level as a power ratio, 10^(RL / 10)
  };
  std::array<Src, kWaterfallSources> src{};
  size_t ns = 0;
  const size_t n = contacts.contact_count();
  Contact c;
  for (size_t i = 0; i < n && ns < kWaterfallSources; ++i) {
    if (!contacts.contact(i, c)) continue;
    const double dn = c.pos_ned_m[0] - own.pos_ned_m[0], de = c.pos_ned_m[1] - own.pos_ned_m[1];
    if (std::hypot(dn, de) > s_.max_range_m) continue;
    const SonarTerms st = terms(c, own);
    const double rl = st.source_level_db - st.transmission_loss_db;
    if (rl < floor_db - 20.0) continue;
    src[ns++] = {std::atan2(de, dn), std::pow(10.0, rl / 10.0)};
  }
  row.seq = rows_;
  row.t_sample_ns = t_ns;
  row.interval_s = static_cast<float>(s_.waterfall_interval_s);
  row.beamwidth_deg = static_cast<float>(s_.beamwidth_rad * 180.0 / kPi);
  row.own_heading_deg = static_cast<float>(wrap_2pi(own.heading_rad) * 180.0 / kPi);
  row.noise_db = static_cast<float>(floor_db);
  const double sigma_beam = std::max(1e-3, s_.beamwidth_rad / 2.355);  // FWHM -> sigma
  std::array<double, kWaterfallBins> p;  // power ratio per bin: the noise, then each source
  for (size_t b = 0; b < kWaterfallBins; ++b) p[b] = std::pow(10.0, (floor_db + rng.normal()) / 10.0);
  // A source reaches the bins within 6 sigma of its bearing (one bin of margin): only those
  // are visited (bins x sources was the cost of a row with many contacts).
  constexpr double kBinRad = 2.0 * kPi / static_cast<double>(kWaterfallBins);
  const size_t reach = static_cast<size_t>(std::ceil(6.0 * sigma_beam / kBinRad)) + 1;
  const size_t span = std::min(kWaterfallBins, 2 * reach + 1);
  for (size_t k = 0; k < ns; ++k) {
    const size_t at = static_cast<size_t>(wrap_2pi(src[k].bearing_rad) / kBinRad) % kWaterfallBins;
    const size_t first = span == kWaterfallBins ? 0 : at + kWaterfallBins - reach;
    for (size_t j = 0; j < span; ++j) {
      const size_t b = (first + j) % kWaterfallBins;
      const double centre = (static_cast<double>(b) + 0.5) * 2.0 * kPi / static_cast<double>(kWaterfallBins);
      const double d = wrap_pi(centre - src[k].bearing_rad) / sigma_beam;
      if (std::fabs(d) < 6.0) p[b] += src[k].power * std::exp(-0.5 * d * d);
    }
  }
  for (size_t b = 0; b < kWaterfallBins; ++b) row.level_db[b] = static_cast<float>(10.0 * std::log10(p[b]));
  return true;
}

}  // namespace keel::kernel::sensors
