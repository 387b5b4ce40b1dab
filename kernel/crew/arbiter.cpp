#include "kernel/crew/arbiter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "kernel/tick_stats.hpp"

namespace keel::kernel::crew {
namespace {
constexpr uint8_t kNoSlot = 0xFF;
constexpr double kDeg = 180.0 / std::numbers::pi;

uint32_t subject_of(StationId s, uint8_t role = kNoRole, uint8_t extra = 0) noexcept {
  return uint32_t{s} | (uint32_t{role} << 8) | (uint32_t{extra} << 16);
}
}  // namespace

double eot_for_speed(const std::array<double, 9>& bells_kn, double speed_kn) noexcept {
  size_t best = 0;
  double best_d = std::fabs(bells_kn[0] - speed_kn);
  for (size_t i = 1; i < bells_kn.size(); ++i) {
    const double d = std::fabs(bells_kn[i] - speed_kn);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return static_cast<double>(best);
}

Arbiter::Arbiter(const CrewConfig& cfg, ControlState& controls, const OwnShip& own, Rejections& rejections)
    : cfg_(cfg), ctl_(controls), own_(own), rej_(rejections) {}

Arbiter::~Arbiter() = default;

bool Arbiter::configure(std::string& error) {
  if (!auth_.configure(cfg_.keys, cfg_.bench_mode, error)) return false;
  autohelm_.configure(cfg_.autohelm);
  for (size_t i = 1; i < kAuthResultCount; ++i) auth_reason_[i] = rej_.reason(kAuthReasonNames[i]);
  r_malformed_ = auth_reason_[static_cast<size_t>(AuthResult::kBadLayout)];
  r_unauthenticated_ = rej_.reason("crew.unauthenticated");
  r_not_holder_ = rej_.reason("crew.not_holder");
  r_field_not_owned_ = rej_.reason("crew.field_not_owned");
  r_out_of_range_ = rej_.reason("crew.out_of_range");
  r_clamped_ = rej_.reason("crew.clamped");
  r_role_held_ = rej_.reason("crew.role_held");
  r_autohelm_ = rej_.reason("crew.autohelm_engaged");
  r_queue_full_ = rej_.reason("crew.queue_full");
  r_silenced_ = rej_.reason("crew.silenced");
  r_not_ood_ = rej_.reason("crew.not_ood");
  r_not_alive_ = rej_.reason("crew.station_not_alive");

  index_.fill(kNoSlot);
  stations_[0] = Station{};
  stations_[0].id = kScenarioStation;
  stations_[0].alive = true;
  stations_[0].seen = true;
  index_[kScenarioStation] = 0;
  station_count_ = 1;
  for (size_t i = 0; i < auth_.station_count(); ++i) {
    Station& s = stations_[station_count_];
    s = Station{};
    s.id = auth_.station_at(i);
    index_[s.id] = static_cast<uint8_t>(station_count_);
    ++station_count_;
  }
  holder_.fill(kNoStation);
  for (const auto& ri : kRoles) {
    if (cfg_.scenario_roles.has(ri.role)) holder_[static_cast<size_t>(ri.role)] = kScenarioStation;
  }
  // Literal details naming the holder, one per (role, station slot), so the kernel thread
  // never formats text.
  held_slots_ = station_count_;
  held_text_.assign(kRoleCount * station_count_, {});
  for (const auto& ri : kRoles) {
    for (size_t s = 0; s < station_count_; ++s) {
      auto& t = held_text_[static_cast<size_t>(ri.role) * station_count_ + s];
      const std::string_view n = auth_.name_of(stations_[s].id);
      std::snprintf(t.data(), t.size(), "%.*s held by station %u %.*s", static_cast<int>(ri.name.size()),
                    ri.name.data(), static_cast<unsigned>(stations_[s].id), static_cast<int>(n.size()), n.data());
    }
  }
  return true;
}

MasterRing* Arbiter::add_master_reader() {
  if (ring_count_ >= kMaxMasterReaders) return nullptr;
  rings_[ring_count_] = std::make_unique<MasterRing>();
  return rings_[ring_count_++].get();
}

void Arbiter::freeze() {}

std::string_view Arbiter::held_detail(Role r, StationId holder) const noexcept {
  const uint8_t slot = index_[holder];
  if (slot == kNoSlot || slot >= held_slots_) return "role held by another station";
  return std::string_view(held_text_[static_cast<size_t>(r) * station_count_ + slot].data());
}

bool Arbiter::admit_bench(StationId id) noexcept {
  if (!cfg_.bench_mode || id == kScenarioStation || id >= kAutohelmHolder) return false;
  if (index_[id] != kNoSlot) return true;
  if (station_count_ >= stations_.size()) return false;
  stations_[station_count_] = Station{};
  stations_[station_count_].id = id;
  index_[id] = static_cast<uint8_t>(station_count_);
  ++station_count_;
  return true;
}

Arbiter::Station* Arbiter::station(StationId id) noexcept {
  const uint8_t slot = index_[id];
  return slot == kNoSlot ? nullptr : &stations_[slot];
}
const Arbiter::Station* Arbiter::station(StationId id) const noexcept {
  const uint8_t slot = index_[id];
  return slot == kNoSlot ? nullptr : &stations_[slot];
}

void Arbiter::refuse(ReasonId reason, uint32_t subject, const TickContext& ctx, std::string_view detail) noexcept {
  rej_.count(reason, ctx.tick, subject, detail);
  ++refused_total_;
  last_refusal_ns_ = ctx.sim_time_ns;
}

void Arbiter::refuse_malformed(uint32_t subject, const TickContext& ctx, std::string_view detail) noexcept {
  refuse(r_malformed_, subject, ctx, detail);
}

void Arbiter::set_holder(Role r, StationId s) noexcept {
  auto& h = holder_[static_cast<size_t>(r)];
  if (h != s) {
    h = s;
    ++generation_;
  }
}

void Arbiter::set_field(Field f, double v) noexcept {
  if (ctl_.get(f) != v) {
    ctl_.set(f, v);
    ++generation_;
  }
}

void Arbiter::on_input(const InputView& in, const TickContext& ctx) noexcept {
  now_ns_ = ctx.sim_time_ns;
  CrewMessage m;
  switch (in.header.kind) {
    case InputKind::kControlInput: {
      std::span<const uint8_t> authenticated, mac;
      if (decode_wire(in.bytes, m, authenticated, mac) != DecodeResult::kOk) {
        refuse(r_malformed_, in.header.channel, ctx, "crew wire: malformed message");
        return;
      }
      if (const Station* s = station(m.station); s && s->silenced) {
        refuse(r_silenced_, subject_of(m.station), ctx, "input from a silenced station");
        return;
      }
      const AuthResult r = auth_.verify_full({m.station, m.role, wire_data_id(m.type), m.counter}, authenticated, mac);
      submit(m, r, subject_of(m.station, m.role), ctx, "crew wire");
      return;
    }
    case InputKind::kOrder:
      if (decode_order(in.bytes, m) != DecodeResult::kOk) {
        refuse(r_malformed_, in.header.channel, ctx, "kOrder: malformed payload");
        return;
      }
      break;
    case InputKind::kClaim:
      if (decode_claim(in.bytes, m) != DecodeResult::kOk) {
        refuse(r_malformed_, in.header.channel, ctx, "kClaim: malformed payload");
        return;
      }
      break;
    case InputKind::kFault: {
      Fault f;
      if (decode_fault(in.bytes, f) != DecodeResult::kOk) {
        refuse(r_malformed_, in.header.channel, ctx, "kFault: malformed payload");
        return;
      }
      if (f.type != FaultType::kSilenceStation) return;  // another part's fault (the vehicle's)
      if (Station* s = station(f.station); s && f.station != kScenarioStation) s->silenced = true;
      return;
    }
    default:
      return;
  }
  // kOrder / kClaim: the scenario/CLI path, unauthenticated: station 0 only.
  if (m.station != kScenarioStation && !cfg_.bench_mode) {
    refuse(r_unauthenticated_, subject_of(m.station), ctx, "scenario input names a station other than 0");
    return;
  }
  if (m.station != kScenarioStation && station(m.station) == nullptr && !admit_bench(m.station)) {
    refuse(auth_reason_[static_cast<size_t>(AuthResult::kUnknownStation)], subject_of(m.station), ctx,
           "bench mode: no free station slot");
    return;
  }
  m.counter = arrival_;
  accept(m, ctx);
}

void Arbiter::submit(const CrewMessage& msg, AuthResult auth, uint32_t subject, const TickContext& ctx,
                     std::string_view detail) noexcept {
  now_ns_ = ctx.sim_time_ns;
  if (auth != AuthResult::kOk) {
    refuse(auth_reason_[static_cast<size_t>(auth)], subject, ctx, detail);
    return;
  }
  if (const Station* s = station(msg.station); s && s->silenced) {
    refuse(r_silenced_, subject, ctx, "input from a silenced station");
    return;
  }
  if (station(msg.station) == nullptr && !admit_bench(msg.station)) {
    refuse(auth_reason_[static_cast<size_t>(AuthResult::kUnknownStation)], subject, ctx, detail);
    return;
  }
  accept(msg, ctx);
}

void Arbiter::accept(const CrewMessage& m, const TickContext& ctx) noexcept {
  Station* s = station(m.station);
  if (s == nullptr) return;
  s->last_seen_ns = ctx.sim_time_ns;
  s->seen = true;
  s->alive = true;
  s->lost = false;
  const uint32_t arrival = arrival_++;
  switch (m.type) {
    case MessageType::kHeartbeat:
      return;
    case MessageType::kControl:
      if (control_count_ >= kMaxControls) {
        refuse(r_queue_full_, subject_of(m.station), ctx, "too many control inputs this tick");
        return;
      }
      controls_[control_count_++] = m;
      return;
    case MessageType::kClaim:
    case MessageType::kRelease:
    case MessageType::kAssign:
      if (request_count_ >= kMaxRequests) {
        refuse(r_queue_full_, subject_of(m.station), ctx, "too many claims this tick");
        return;
      }
      requests_[request_count_++] = Request{m.type, m.station, m.counter, arrival, m.roles, m.target};
      return;
  }
}

void Arbiter::check_timeouts(const TickContext& ctx) noexcept {
  const auto timeout_ns = static_cast<int64_t>(std::llround(cfg_.heartbeat_timeout_s * 1e9));
  for (size_t i = 1; i < station_count_; ++i) {
    Station& s = stations_[i];
    if (s.alive && ctx.sim_time_ns - s.last_seen_ns > timeout_ns) s.alive = false;
    if (s.alive) continue;
    bool held = false;
    for (const auto& ri : kRoles) {
      if (holds(s.id, ri.role)) {
        held = true;
        set_holder(ri.role, kNoStation);
      }
    }
    if (held) {
      s.lost = true;
      lost_station_ = s.id;
      ++stations_lost_;
      ++generation_;
    }
  }
  for (const auto& ri : kRoles) {
    Relief& rl = relief_[static_cast<size_t>(ri.role)];
    if (rl.claimant != kNoStation && ctx.sim_time_ns > rl.expires_ns) {
      rl = Relief{};
      ++reliefs_expired_;
    }
  }
}

void Arbiter::claim(const Request& q, Role r, const TickContext& ctx) noexcept {
  Station* s = station(q.station);
  const StationId h = holder_[static_cast<size_t>(r)];
  s->last_claim_role = static_cast<uint8_t>(r);
  if (h == q.station) {
    s->last_claim_granted = true;
    s->last_claim_holder = h;
    return;
  }
  const Station* hs = h == kNoStation ? nullptr : station(h);
  const bool free = h == kNoStation || h == kScenarioStation || hs == nullptr || !hs->alive;
  if (free) {
    if (h != kNoStation) ++handovers_;
    set_holder(r, q.station);
    s->last_claim_granted = true;
    s->last_claim_holder = q.station;
    Relief& rl = relief_[static_cast<size_t>(r)];
    if (rl.claimant == q.station) rl = Relief{};
    return;
  }
  s->last_claim_granted = false;
  s->last_claim_holder = h;
  ++generation_;
  refuse(r_role_held_, subject_of(q.station, static_cast<uint8_t>(r), h), ctx, held_detail(r, h));
  // Pending as a relief request, unless another station's request is still pending (the
  // first to ask is relieved first; an expired one was cleared in check_timeouts).
  Relief& rl = relief_[static_cast<size_t>(r)];
  if (rl.claimant == kNoStation || rl.claimant == q.station) {
    rl = Relief{q.station, ctx.sim_time_ns,
                ctx.sim_time_ns + static_cast<int64_t>(std::llround(cfg_.relief_timeout_s * 1e9))};
  }
}

void Arbiter::release(const Request& q, Role r, const TickContext& ctx) noexcept {
  if (!holds(q.station, r)) {
    refuse(r_not_holder_, subject_of(q.station, static_cast<uint8_t>(r)), ctx, "release of a role not held");
    return;
  }
  Relief& rl = relief_[static_cast<size_t>(r)];
  const Station* c = rl.claimant == kNoStation ? nullptr : station(rl.claimant);
  if (c != nullptr && c->alive && rl.claimant != q.station && ctx.sim_time_ns <= rl.expires_ns) {
    // The relief: straight to the waiting claimant, no tick without a holder.
    last_relief_[static_cast<size_t>(r)] = ReliefRecord{q.station, rl.claimant, rl.asked_ns, ctx.sim_time_ns};
    set_holder(r, rl.claimant);
    Station* cs = station(rl.claimant);
    cs->last_claim_role = static_cast<uint8_t>(r);
    cs->last_claim_granted = true;
    cs->last_claim_holder = rl.claimant;
    ++handovers_;
  } else {
    set_holder(r, kNoStation);
  }
  rl = Relief{};
}

void Arbiter::assign(const Request& q, Role r, const TickContext& ctx) noexcept {
  if (!holds(q.station, Role::kOod)) {
    refuse(r_not_ood_, subject_of(q.station, static_cast<uint8_t>(r)), ctx, "assign by a station not holding OOD");
    return;
  }
  if (q.target != kNoStation && station(q.target) == nullptr) {
    refuse(auth_reason_[static_cast<size_t>(AuthResult::kUnknownStation)], subject_of(q.target), ctx,
           "assign to an unknown station");
    return;
  }
  if (q.target != kNoStation && !station(q.target)->alive) {
    refuse(r_not_alive_, subject_of(q.target, static_cast<uint8_t>(r)), ctx, "assign to a station not heard from");
    return;
  }
  if (holder_[static_cast<size_t>(r)] != q.target) ++handovers_;
  set_holder(r, q.target);
  relief_[static_cast<size_t>(r)] = Relief{};
}

void Arbiter::resolve_requests(const TickContext& ctx) noexcept {
  if (request_count_ == 0) return;
  // Deterministic order: station id, then the station's counter, then arrival.
  std::sort(requests_.begin(), requests_.begin() + static_cast<std::ptrdiff_t>(request_count_),
            [](const Request& a, const Request& b) {
              if (a.station != b.station) return a.station < b.station;
              if (a.seq != b.seq) return a.seq < b.seq;
              return a.arrival < b.arrival;
            });
  for (size_t i = 0; i < request_count_; ++i) {
    const Request& q = requests_[i];
    for (const auto& ri : kRoles) {
      if (!q.roles.has(ri.role)) continue;
      switch (q.type) {
        case MessageType::kClaim:
          claim(q, ri.role, ctx);
          break;
        case MessageType::kRelease:
          release(q, ri.role, ctx);
          break;
        case MessageType::kAssign:
          assign(q, ri.role, ctx);
          break;
        default:
          break;
      }
    }
  }
  request_count_ = 0;
}

void Arbiter::apply_control(const CrewMessage& m, const TickContext& ctx) noexcept {
  const auto label = role_from_wire(m.role);
  if (m.role != kNoRole && !label) {
    refuse(r_malformed_, subject_of(m.station, m.role), ctx, "input labelled with an unknown role");
    return;
  }
  if (label && !holds(m.station, *label)) {
    refuse(r_not_holder_, subject_of(m.station, m.role), ctx, "input labelled with a role not held");
    return;
  }
  for (uint8_t i = 0; i < m.count; ++i) {
    const Field f = m.fields[i].field;
    const Role o = owner(f);
    const uint32_t subj = subject_of(m.station, m.role, static_cast<uint8_t>(f));
    if (label && o != *label) {
      refuse(r_field_not_owned_, subj, ctx, "field not owned by the input's role");
      continue;
    }
    if (!label && !holds(m.station, o)) {
      refuse(r_not_holder_, subj, ctx, "field of a role the station does not hold");
      continue;
    }
    if (o == Role::kHelmsman && ctl_.get(Field::kAutohelm) != 0.0) {
      refuse(r_autohelm_, subj, ctx, "helm field while the autohelm is engaged");
      continue;
    }
    double v = 0;
    switch (range(f, m.fields[i].value, v)) {
      case RangeOutcome::kRefused:
        refuse(r_out_of_range_, subj, ctx, "value outside the field's range");
        continue;
      case RangeOutcome::kClamped:
        refuse(r_clamped_, subj, ctx, "value clamped to the field's range");
        break;
      case RangeOutcome::kInRange:
        break;
    }
    set_field(f, v);
    if (f == Field::kOrderedCourseDeg || f == Field::kOrderedDepthM || f == Field::kOrderedSpeedKn) {
      orders_given_ |= uint64_t{1} << static_cast<unsigned>(f);
    }
  }
}

void Arbiter::run_autohelm(const TickContext& ctx) noexcept {
  const bool engage = holder(Role::kHelmsman) == kNoStation || ctl_.get(Field::kAutohelm) != 0.0;
  if (engage && !autohelm_engaged_) {
    autohelm_.reset();
    // Orders never given: hold what the boat is doing now.
    auto take = [&](Field f, double v) {
      if ((orders_given_ & (uint64_t{1} << static_cast<unsigned>(f))) == 0) {
        double out = 0;
        if (range(f, v, out) != RangeOutcome::kRefused) set_field(f, out);
        orders_given_ |= uint64_t{1} << static_cast<unsigned>(f);
      }
    };
    double course = own_.heading_rad * kDeg;
    if (course < 0) course += 360.0;
    take(Field::kOrderedCourseDeg, course);
    take(Field::kOrderedDepthM, std::max(0.0, own_.pos_ned_m[2]));
    take(Field::kOrderedSpeedKn, own_.vel_body_mps[0] / kMpsPerKnot);
    ++generation_;
  } else if (!engage && autohelm_engaged_) {
    ++generation_;
  }
  autohelm_engaged_ = engage;
  if (!engage) return;
  ++ticks_autohelm_;
  const AutohelmOrders orders{ctl_.get(Field::kOrderedCourseDeg), ctl_.get(Field::kOrderedDepthM),
                              ctl_.get(Field::kOrderedSpeedKn)};
  const HelmCommand c = autohelm_.compute(own_, orders, ctx.dt_s);
  double v = 0;
  if (range(Field::kRudderDeg, c.rudder_deg, v) != RangeOutcome::kRefused) set_field(Field::kRudderDeg, v);
  if (range(Field::kSternPlanesDeg, c.stern_planes_deg, v) != RangeOutcome::kRefused) {
    set_field(Field::kSternPlanesDeg, v);
  }
  if (range(Field::kFairwaterPlanesDeg, c.fairwater_planes_deg, v) != RangeOutcome::kRefused) {
    set_field(Field::kFairwaterPlanesDeg, v);
  }
  if (range(Field::kRpm, c.rpm, v) != RangeOutcome::kRefused) set_field(Field::kRpm, v);
  set_field(Field::kEot, eot_for_speed(cfg_.eot_speeds_kn, orders.speed_kn));
}

void Arbiter::arbitrate(const TickContext& ctx) noexcept {
  now_ns_ = ctx.sim_time_ns;
  check_timeouts(ctx);
  resolve_requests(ctx);
  for (size_t i = 0; i < control_count_; ++i) apply_control(controls_[i], ctx);
  control_count_ = 0;
  arrival_ = 0;
  run_autohelm(ctx);
  if (holder(Role::kHelmsman) == kNoStation) ++ticks_helm_free_;
}

void Arbiter::emit(const TickContext& ctx) noexcept {
  MasterState& m = master_;
  m.tick = ctx.tick;
  m.t_sample_ns = ctx.sim_time_ns;
  m.control_generation = generation_;
  m.controls = ctl_.value;
  m.ordered_course_deg = ctl_.get(Field::kOrderedCourseDeg);
  m.ordered_depth_m = ctl_.get(Field::kOrderedDepthM);
  m.ordered_speed_kn = ctl_.get(Field::kOrderedSpeedKn);
  double course = own_.heading_rad * kDeg;
  if (course < 0) course += 360.0;
  m.course_deg = course;
  m.depth_m = own_.pos_ned_m[2];
  m.speed_kn = own_.speed_mps / kMpsPerKnot;
  m.holder.fill(kNoStation);
  for (const auto& ri : kRoles) m.holder[static_cast<size_t>(ri.role)] = holder(ri.role);
  if (autohelm_engaged_) m.holder[static_cast<size_t>(Role::kHelmsman)] = kAutohelmHolder;
  uint32_t alarms = 0;
  bool any_lost = false;
  for (size_t i = 1; i < station_count_; ++i) any_lost = any_lost || stations_[i].lost;
  if (any_lost) alarms |= kAlarmConsoleLost;
  const auto hold_ns = static_cast<int64_t>(std::llround(cfg_.alarm_hold_s * 1e9));
  if (last_refusal_ns_ >= 0 && ctx.sim_time_ns - last_refusal_ns_ <= hold_ns) alarms |= kAlarmInputsRefused;
  if (autohelm_engaged_) alarms |= kAlarmAutohelmEngaged;
  if (cfg_.bench_mode) alarms |= kAlarmBenchMode;
  if (!cfg_.keys_loaded) alarms |= kAlarmNoKeys;
  // I/O alarms are shown, never hashed (the master state is not part of the state hash).
  if (io_alarms_ != nullptr && io_alarms_->has(kIoAlarmLogWrite)) alarms |= kAlarmLogWriteFailed;
  if (io_alarms_ != nullptr && io_alarms_->has(kIoAlarmDisSend)) alarms |= kAlarmDisSendFailed;
  if (deadline_stats_ != nullptr) {
    const uint64_t misses = deadline_stats_->overruns + deadline_stats_->skipped_slots;
    if (misses != deadline_misses_seen_) {
      deadline_misses_seen_ = misses;
      deadline_missed_ns_ = ctx.sim_time_ns;
    }
    if (deadline_missed_ns_ >= 0 && ctx.sim_time_ns - deadline_missed_ns_ <= hold_ns) alarms |= kAlarmDeadlineMissed;
  }
  if (bus_ != nullptr && bus_->bus_off_shown(ctx.sim_time_ns)) alarms |= kAlarmCanBusOff;
  if (weapons_readout_ != nullptr && (weapons_readout_->alarms & weapons::kAlarmOwnShipHit) != 0) {
    alarms |= kAlarmOwnShipHit;
  }
  m.alarms = alarms;
  m.lost_station = lost_station_;
  m.station_count = static_cast<uint8_t>(station_count_);
  m.refused_total = refused_total_;
  for (size_t i = 0; i < m.stations.size(); ++i) {
    StationStatus& st = m.stations[i];
    if (i >= station_count_) {
      st = StationStatus{};
      continue;
    }
    const Station& s = stations_[i];
    RoleSet held;
    for (const auto& ri : kRoles) {
      if (holds(s.id, ri.role)) held.add(ri.role);
    }
    st.id = s.id;
    st.roles = held.bits();
    st.alive = s.alive ? 1 : 0;
    st.lost = s.lost ? 1 : 0;
    st.last_claim_role = s.last_claim_role;
    st.last_claim_granted = s.last_claim_granted ? 1 : 0;
    st.last_claim_holder = s.last_claim_holder;
    st.last_counter = s.id == kScenarioStation ? 0 : auth_.last_counter(s.id);
  }
  if (sensor_readout_ != nullptr) m.sensors = *sensor_readout_;
  if (weapons_readout_ != nullptr) m.weapons = *weapons_readout_;
  master_box_.write(m);
  for (size_t i = 0; i < ring_count_; ++i) rings_[i]->push(m);
}

void Arbiter::hash_state(StateHasher& h) const noexcept {
  ctl_.hash_state(h);
  auth_.hash_state(h);
  autohelm_.hash_state(h);
  for (StationId s : holder_) h.u64(s);
  for (const auto& r : relief_) {
    h.u64(r.claimant);
    h.i64(r.asked_ns);
    h.i64(r.expires_ns);
  }
  for (const auto& r : last_relief_) {
    h.u64(r.from);
    h.u64(r.to);
    h.i64(r.asked_ns);
    h.i64(r.granted_ns);
  }
  h.u64(reliefs_expired_);
  for (size_t i = 0; i < station_count_; ++i) {
    const Station& s = stations_[i];
    h.u64(s.id);
    h.i64(s.last_seen_ns);
    h.u64((s.seen ? 1u : 0u) | (s.alive ? 2u : 0u) | (s.lost ? 4u : 0u) | (s.silenced ? 8u : 0u));
  }
  h.boolean(autohelm_engaged_);
  h.u64(orders_given_);
  h.u64(generation_);
  h.u64(stations_lost_);
  h.u64(handovers_);
}

void Arbiter::status(StatusFigures& out) const noexcept {
  out.add("helm", static_cast<double>(autohelm_engaged_ ? kAutohelmHolder : holder(Role::kHelmsman)), "%.0f");
  out.add("refused", static_cast<double>(refused_total_), "%.0f");
}

}  // namespace keel::kernel::crew
