#include "kernel/sensors/sensors.hpp"

#include <cmath>
#include <numbers>

namespace keel::kernel::sensors {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMpsToKn = 3600.0 / 1852.0;
int64_t to_ns(double s) noexcept { return static_cast<int64_t>(std::llround(s * 1e9)); }
}  // namespace

SensorsComponent::SensorsComponent(const SensorsConfig& cfg, const ControlState& controls, const OwnShip& own,
                                   const kernel::ContactList* contacts, const dynamics::WaveField& waves,
                                   Rejections& rejections)
    : cfg_(cfg),
      controls_(controls),
      own_(own),
      contacts_(contacts),
      rej_(rejections),
      periscope_(cfg_, waves),
      sonar_(cfg_, waves.config().state),
      trackers_(std::make_unique<TrackerTable>()),
      rng_(cfg.environment.seed),
      waterfall_rng_(cfg.environment.seed ^ kWaterfallSeedSalt) {
  for (size_t i = 1; i < kSightCount; ++i) sight_reason_[i] = rej_.reason(kSightReasons[i]);
  r_no_solution_ = rej_.reason("tma.no_solution");
  r_trackers_full_ = rej_.reason("sensors.trackers_full");
}

WaterfallRing* SensorsComponent::add_waterfall_reader() {
  if (ring_count_ >= kMaxWaterfallReaders) return nullptr;
  rings_[ring_count_] = std::make_unique<WaterfallRing>();
  return rings_[ring_count_++].get();
}

namespace {
class EmptyContacts final : public kernel::ContactList {
 public:
  [[nodiscard]] size_t contact_count() const noexcept override { return 0; }
  bool contact(size_t, Contact&) const noexcept override { return false; }
};
const EmptyContacts kNoContacts;
}  // namespace

void SensorsComponent::do_mark(int64_t t_ns, uint64_t tick) noexcept {
  const kernel::ContactList& cl = contacts_ != nullptr ? *contacts_ : static_cast<const kernel::ContactList&>(kNoContacts);
  const MarkResult m = periscope_.mark(cl, own_, controls_.get(Field::kStadimeterHeightM), t_ns, rng_);
  if (m.sight != Sight::kVisible) {
    const auto s = static_cast<size_t>(m.sight);
    ++mark_refusals_;
    ++refused_by_sight_[s];
    last_refusal_ = static_cast<uint8_t>(m.sight);
    rej_.count(sight_reason_[s], tick, static_cast<uint32_t>(m.contact & 0xFFFFu), "periscope mark refused");
    return;
  }
  ++marks_;
  last_mark_ = m.obs;
  if (Tracker* t = trackers_->for_contact(m.obs.contact, t_ns)) {
    trackers_->append(*t, m.obs);
    last_mark_.tracker = t->number;
  }
}

uint8_t SensorsComponent::shown_tracker() const noexcept {
  const auto sel = static_cast<size_t>(controls_.get(Field::kTmaTracker));
  if (sel != 0) return static_cast<uint8_t>(sel);
  if (last_mark_.tracker != 0) return last_mark_.tracker;
  return trackers_->number(1) != nullptr ? 1 : 0;
}

void SensorsComponent::step(const TickContext& ctx) noexcept {
  const int64_t t_ns = own_.t_sample_ns != 0 ? own_.t_sample_ns : ctx.sim_time_ns + ctx.dt_ns;
  periscope_.step(controls_, own_, ctx.dt_s, static_cast<double>(t_ns) * 1e-9);
  const kernel::ContactList& cl = contacts_ != nullptr ? *contacts_ : static_cast<const kernel::ContactList&>(kNoContacts);

  const double mark_ctl = controls_.get(Field::kPeriscopeMark);
  if (mark_ctl != 0 && last_mark_ctl_ == 0 && cfg_.periscope.present) do_mark(t_ns, ctx.tick);
  last_mark_ctl_ = mark_ctl;

  (void)sonar_.step(cl, own_, t_ns, *trackers_, rng_);
  if (trackers_->full() != trackers_full_seen_) {
    trackers_full_seen_ = trackers_->full();
    rej_.count(r_trackers_full_, ctx.tick, 0, "every tracker taken");
  }
  // Rows every interval from their own error stream, computed only when a display reads
  // them; without a reader the schedule, the row count and the stream advance exactly as
  // computing them would, so the simulation (its hash, the bearings' errors) is the same
  // with DDS attached or not and a live run with a display replays to the same state.
  if (ring_count_ == 0) {
    (void)sonar_.skip_waterfall(t_ns, waterfall_rng_);
  } else if (sonar_.waterfall(cl, own_, t_ns, waterfall_rng_, row_)) {
    for (size_t i = 0; i < ring_count_; ++i) rings_[i]->push(row_);
  }

  // Target motion analysis on the shown tracker, every solve interval.
  const uint8_t shown = shown_tracker();
  // A newly shown tracker is solved at once, but never more than once a second.
  const bool changed = shown != solution_.tracker && t_ns - last_solve_ns_ >= 1'000'000'000;
  if (t_ns >= next_solve_ns_ || changed) {
    next_solve_ns_ = t_ns + to_ns(cfg_.tma.solve_interval_s);
    last_solve_ns_ = t_ns;
    if (const Tracker* tr = trackers_->number(shown)) {
      solution_ = solve_tma(*tr, cfg_.tma, t_ns, own_.pos_ned_m[0], own_.pos_ned_m[1]);
    } else {
      solution_ = TmaSolution{};
      solution_.tracker = shown;
    }
  }
  const double send_ctl = controls_.get(Field::kSolutionSend);
  if (send_ctl != 0 && last_send_ctl_ == 0) {
    if (solution_.converged) {
      sent_ = solution_;
      ++sent_count_;
    } else {
      rej_.count(r_no_solution_, ctx.tick, shown, "no converged solution to send");
    }
  }
  last_send_ctl_ = send_ctl;
  in_view_ = 0;
  if (periscope_.raised()) {
    const size_t n = cl.contact_count();
    Contact c;
    for (size_t i = 0; i < n; ++i) {
      if (cl.contact(i, c) && periscope_.look(c, own_).sight == Sight::kVisible) ++in_view_;
    }
  }
  fill_readout();
}

void SensorsComponent::fill_readout() noexcept {
  SensorReadout& r = readout_;
  r.periscope_present = cfg_.periscope.present ? 1 : 0;
  r.mast = static_cast<uint8_t>(periscope_.mast());
  r.zoom = periscope_.zoom_high() ? 1 : 0;
  r.last_refusal = last_refusal_;
  r.alarms = periscope_.alarms();
  r.mast_position = periscope_.mast_position();
  r.magnification = periscope_.magnification();
  r.fov_deg = periscope_.fov_rad() * kRadToDeg;
  r.azimuth_rel_deg = periscope_.azimuth_rel_rad() * kRadToDeg;
  r.azimuth_true_deg = periscope_.azimuth_true_rad() * kRadToDeg;
  r.elevation_deg = periscope_.elevation_rad() * kRadToDeg;
  r.head_above_sea_m = periscope_.head_above_sea_m();
  r.marks = static_cast<uint32_t>(marks_);
  r.mark_refusals = static_cast<uint32_t>(mark_refusals_);
  r.in_view = in_view_;
  r.solutions_sent = static_cast<uint32_t>(sent_count_);
  MarkReadout& m = r.last_mark;
  m.valid = marks_ > 0 ? 1 : 0;
  m.tracker = last_mark_.tracker;
  m.source = static_cast<uint8_t>(last_mark_.source);
  m.range_valid = last_mark_.has_range() ? 1 : 0;
  m.t_ns = last_mark_.t_ns;
  m.bearing_deg = last_mark_.bearing_rad * kRadToDeg;
  m.bearing_sigma_deg = last_mark_.bearing_sigma_rad * kRadToDeg;
  m.range_m = last_mark_.range_m;
  m.range_sigma_m = last_mark_.range_sigma_m;
  m.contact = last_mark_.contact;
  // The most recently observed trackers first (ties: lower number first).
  r.trackers = {};
  std::array<const Tracker*, kMaxTrackers> order{};
  size_t n = 0;
  for (size_t i = 1; i <= kMaxTrackers; ++i) {
    if (const Tracker* t = trackers_->number(i)) order[n++] = t;
  }
  for (size_t i = 1; i < n; ++i) {  // insertion sort, newest first
    const Tracker* t = order[i];
    size_t j = i;
    while (j > 0 && order[j - 1]->last_t_ns < t->last_t_ns) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = t;
  }
  for (size_t i = 0; i < n && i < kReadoutTrackers; ++i) {
    const Tracker& t = *order[i];
    TrackerReadout& o = r.trackers[i];
    o.number = t.number;
    o.sources = t.sources;
    o.held = t.held ? 1 : 0;
    o.observations = static_cast<uint32_t>(t.observations);
    o.last_t_ns = t.last_t_ns;
    o.bearing_deg = t.last.bearing_rad * kRadToDeg;
    o.signal_excess_db = t.signal_excess_db;
  }
  SolutionReadout& s = r.solution;
  s.valid = solution_.valid ? 1 : 0;
  s.converged = solution_.converged ? 1 : 0;
  s.tracker = solution_.tracker;
  s.observations = solution_.observations;
  s.t_ns = solution_.t_ns;
  s.range_m = solution_.range_m;
  s.range_sigma_m = solution_.range_sigma_m;
  s.bearing_deg = solution_.bearing_rad * kRadToDeg;
  s.course_deg = solution_.course_rad * kRadToDeg;
  s.course_sigma_deg = solution_.course_sigma_rad * kRadToDeg;
  s.speed_kn = solution_.speed_mps * kMpsToKn;
  s.speed_sigma_kn = solution_.speed_sigma_mps * kMpsToKn;
}

void SensorsComponent::hash_state(StateHasher& h) const noexcept {
  periscope_.hash_state(h);
  sonar_.hash_state(h);
  trackers_->hash_state(h);
  rng_.hash_state(h);
  waterfall_rng_.hash_state(h);
  h.f64(last_mark_ctl_);
  h.f64(last_send_ctl_);
  h.u64(marks_);
  h.u64(mark_refusals_);
  last_mark_.hash(h);
  h.i64(next_solve_ns_);
  h.i64(last_solve_ns_);
  solution_.hash(h);
  sent_.hash(h);
  h.u64(sent_count_);
  h.u64(in_view_);
}

void SensorsComponent::status(StatusFigures& out) const noexcept {
  if (cfg_.periscope.present) out.add("mast", periscope_.mast_position(), "%.2f");
  if (solution_.valid) out.add("tma_km", solution_.range_m / 1000.0, "%.1f");
}

}  // namespace keel::kernel::sensors
