// DIS component (see dis_component.hpp).
#include "net/dis/dis_component.hpp"

namespace keel::net::dis {

namespace {

// Literal details for refusal events (the kernel thread never formats text).
std::string_view detail_of(Error e) noexcept {
  switch (e) {
    case Error::kTruncated: return "PDU shorter than its fixed part or header length";
    case Error::kLengthMismatch: return "header length disagrees with PDU/datagram";
    case Error::kCountOverrun: return "record count or datum length overruns PDU";
    case Error::kUnknownVersion: return "protocol version not 5, 6 or 7";
    case Error::kNonFinite: return "NaN/Inf in location, velocity or orientation";
    case Error::kOk:
    case Error::kUnsupported: break;
  }
  return "";
}

constexpr uint8_t kTransmitUpdates = 0x02;  // Stop/Freeze frozen behavior bits
constexpr uint8_t kProcessUpdates = 0x04;
constexpr uint8_t kDefaultFrozenBehavior = kTransmitUpdates | kProcessUpdates;

}  // namespace

DisComponent::DisComponent(const DisConfig& cfg, const kernel::OwnShip& own, const dynamics::NedOrigin& origin,
                           kernel::Rejections& rejections, DatagramSink* sink)
    : cfg_(cfg),
      own_(own),
      rej_(rejections),
      sink_(sink),
      table_(cfg.remote_capacity, static_cast<int64_t>(cfg.timeout_multiplier * cfg.heartbeat_s * 1e9), origin,
             static_cast<int64_t>(cfg.resync_s * 1e9), cfg.resync_updates),
      own_entity_(cfg) {
  for (size_t i = 0; i < kErrorCount; ++i) {
    const std::string_view n = reason_name(static_cast<Error>(i));
    if (!n.empty()) reason_ids_[i] = rejections.reason(n);
  }
  table_full_id_ = rejections.reason("dis.table_full");
  out_of_bounds_id_ = rejections.reason("dis.out_of_bounds");
  siman_refused_id_ = rejections.reason("dis.siman_refused");
  frozen_behavior_ = kDefaultFrozenBehavior;
}

Header DisComponent::header_now(int64_t t_ns) const noexcept {
  Header h;
  h.version = cfg_.version;
  h.exercise = cfg_.exercise;
  h.timestamp = timestamp_from_ns(t_ns, false);
  return h;
}

void DisComponent::transmit(std::span<const uint8_t> bytes) noexcept {
  if (bytes.empty() || sink_ == nullptr) return;
  if (!sink_->send(bytes)) ++stats_.tx_refused;
}

bool DisComponent::addressed_to_us(const EntityId& r) const noexcept {
  const bool site = r.site == kAllSites || r.site == cfg_.id.site;
  const bool app = r.application == kAllApplications || r.application == cfg_.id.application;
  const bool ent = r.entity == 0 || r.entity == kAllEntities || r.entity == cfg_.id.entity;
  return site && app && ent;
}

void DisComponent::on_input(const kernel::InputView& in, const kernel::TickContext& ctx) noexcept {
  if (in.header.kind != kernel::InputKind::kDisPdu) return;
  t_now_ns_ = ctx.sim_time_ns;
  ++stats_.datagrams;
  decode_datagram(in.bytes, scratch_,
                  [&](Error e, const AnyPdu& p, std::span<const uint8_t>) { handle_pdu(e, p, ctx); });
}

void DisComponent::handle_pdu(Error e, const AnyPdu& p, const kernel::TickContext& ctx) noexcept {
  ++stats_.pdus;
  if (e == Error::kUnsupported) {
    ++stats_.skipped_by_type[p.header.type];
    return;
  }
  if (e != Error::kOk) {
    ++stats_.refused;
    rej_.count(reason_ids_[static_cast<size_t>(e)], ctx.tick, p.header.type, detail_of(e));
    return;
  }
  std::string_view bad_field;
  switch (static_cast<PduType>(p.header.type)) {
    case PduType::kEntityState: bad_field = out_of_bounds_field(p.entity_state); break;
    case PduType::kFire: bad_field = out_of_bounds_field(p.fire); break;
    case PduType::kDetonation: bad_field = out_of_bounds_field(p.detonation); break;
    default: break;
  }
  if (!bad_field.empty()) {
    ++stats_.refused;
    rej_.count(out_of_bounds_id_, ctx.tick, p.header.type, bad_field);
    return;
  }
  ++stats_.received_by_type[p.header.type];
  if (p.header.exercise != cfg_.exercise) {
    ++stats_.other_exercise;
    return;
  }
  switch (static_cast<PduType>(p.header.type)) {
    case PduType::kEntityState: handle_entity_state(p.entity_state, ctx); break;
    case PduType::kStartResume:
    case PduType::kStopFreeze: handle_siman(p, ctx); break;
    case PduType::kFire: ++stats_.fire_received; break;
    case PduType::kDetonation:
      ++stats_.detonation_received;
      if (!(p.detonation.firing.site == cfg_.id.site && p.detonation.firing.application == cfg_.id.application) &&
          remote_det_count_ < kMaxRemoteDetonations) {
        remote_dets_[remote_det_count_++] = {p.detonation.firing, p.detonation.location_m, p.detonation.result};
      }
      break;
    case PduType::kSetData:
    case PduType::kData:
    case PduType::kComment:
      ++stats_.datum_pdus;
      stats_.datum_bytes += p.datum.variable_bytes;
      break;
    case PduType::kAcknowledge: break;
  }
}

void DisComponent::handle_entity_state(const EntityState& es, const kernel::TickContext& ctx) noexcept {
  if (es.id == cfg_.id) {
    ++stats_.own_echoes;
    return;
  }
  if (ctx.frozen && (frozen_behavior_ & kProcessUpdates) == 0) return;
  const Status s = table_.update(es, ctx.sim_time_ns);
  if (s == Status::kOk) {
    ++stats_.entity_updates;
  } else if (s == Status::kFull) {
    rej_.count(table_full_id_, ctx.tick, es.id.entity, "remote entity table full (dis.remote_capacity)");
  } else {
    ++stats_.out_of_order;
  }
}

void DisComponent::handle_siman(const AnyPdu& p, const kernel::TickContext& ctx) noexcept {
  const bool stop = p.header.type == static_cast<uint8_t>(PduType::kStopFreeze);
  const EntityId& from = stop ? p.stop_freeze.originating : p.start_resume.originating;
  const EntityId& to = stop ? p.stop_freeze.receiving : p.start_resume.receiving;
  if (!addressed_to_us(to)) {
    ++stats_.siman_not_addressed;
    return;
  }
  // Opt-in: only the configured simulation manager may freeze or resume Keel (DIS has no
  // authentication; docs/decisions/dis-002-wire-trust.md). Refused without an Acknowledge.
  const bool from_manager = cfg_.siman_manager_set && from.site == cfg_.siman_site &&
                            (cfg_.siman_application == kAllApplications || from.application == cfg_.siman_application);
  if (!from_manager) {
    ++stats_.siman_refused;
    rej_.count(siman_refused_id_, ctx.tick, p.header.type,
               cfg_.siman_manager_set ? "not from [dis] simulation_manager" : "no [dis] simulation_manager configured");
    return;
  }
  if (ctx.control) ctx.control->request_freeze(stop);
  if (stop) {
    ++stats_.freezes;
    frozen_behavior_ = p.stop_freeze.frozen_behavior;
    resume_pending_ = false;
  } else {
    ++stats_.resumes;
    // The kernel resumes at the next tick: until then this tick is still frozen, and the
    // frozen behaviour in force still applies (with transmit clear, nothing is sent; the
    // first Entity State after the resume carries no frozen bit).
    resume_pending_ = true;
  }
  Acknowledge a;
  a.header = header_now(ctx.sim_time_ns);
  a.originating = {cfg_.id.site, cfg_.id.application, 0};
  a.receiving = from;
  a.ack_flag = static_cast<uint16_t>(stop ? AckFlag::kStopFreeze : AckFlag::kStartResume);
  a.response_flag = static_cast<uint16_t>(ResponseFlag::kAbleToComply);
  a.request_id = stop ? p.stop_freeze.request_id : p.start_resume.request_id;
  const size_t n = encode(a, tx_buf_);
  ++stats_.acks_sent;
  transmit(std::span<const uint8_t>(tx_buf_.data(), n));
}

void DisComponent::step(const kernel::TickContext& ctx) noexcept {
  t_now_ns_ = ctx.sim_time_ns + ctx.dt_ns;
  table_.step(t_now_ns_);
}

void DisComponent::emit(const kernel::TickContext& ctx) noexcept {
  if (resume_pending_ && !ctx.frozen) {
    frozen_behavior_ = kDefaultFrozenBehavior;
    resume_pending_ = false;
  }
  remote_det_count_ = 0;  // the weapons read them in step
  if (!cfg_.enabled) return;
  if (ctx.frozen && (frozen_behavior_ & kTransmitUpdates) == 0) return;
  const int64_t tick_time_ns = static_cast<int64_t>(ctx.tick) * ctx.dt_ns;
  const SendReason why = own_entity_.update(own_, ctx.frozen, tick_time_ns, es_out_);
  if (why == SendReason::kNone) return;
  const size_t n = encode(es_out_, tx_buf_);
  if (n == 0) return;
  own_entity_.sent(es_out_, own_.t_sample_ns, tick_time_ns, why);
  ++stats_.es_sent;
  transmit(std::span<const uint8_t>(tx_buf_.data(), n));
}

EventId DisComponent::send_fire(const FireRequest& f, const kernel::TickContext& ctx) noexcept {
  EventId e;
  send_fire_at(f, ctx.sim_time_ns, e);
  return e;
}

void DisComponent::send_fire_at(const FireRequest& f, int64_t t_ns, EventId& event) noexcept {
  Fire p;
  p.header = header_now(t_ns);
  p.firing = cfg_.id;
  p.target = f.target;
  p.munition = f.munition;
  p.event = {cfg_.id.site, cfg_.id.application, next_event_};
  next_event_ = static_cast<uint16_t>(next_event_ == 0xFFFF ? 1 : next_event_ + 1);
  p.fire_mission = f.fire_mission;
  p.location_m = f.location_ecef_m;
  p.descriptor = f.descriptor;
  p.velocity_mps = f.velocity_ecef_mps;
  p.range_m = f.range_m;
  const size_t n = encode(p, tx_buf_);
  ++stats_.fire_sent;
  transmit(std::span<const uint8_t>(tx_buf_.data(), n));
  event = p.event;
}

void DisComponent::send_detonation(const DetonationRequest& d, const kernel::TickContext& ctx) noexcept {
  send_detonation_at(d, ctx.sim_time_ns);
}

void DisComponent::send_entity_state(EntityState& es, int64_t t_ns) noexcept {
  es.header = header_now(t_ns);
  const size_t n = encode(es, tx_buf_);
  if (n == 0) return;
  ++stats_.weapon_es_sent;
  transmit(std::span<const uint8_t>(tx_buf_.data(), n));
}

void DisComponent::send_detonation_at(const DetonationRequest& d, int64_t t_ns) noexcept {
  Detonation p;
  p.header = header_now(t_ns);
  p.firing = cfg_.id;
  p.target = d.target;
  p.munition = d.munition;
  p.event = d.event;
  p.velocity_mps = d.velocity_ecef_mps;
  p.location_m = d.location_ecef_m;
  p.descriptor = d.descriptor;
  p.location_entity_m = d.location_entity_m;
  p.result = static_cast<uint8_t>(d.result);
  const size_t n = encode(p, tx_buf_);
  ++stats_.detonation_sent;
  transmit(std::span<const uint8_t>(tx_buf_.data(), n));
}

void DisComponent::hash_state(kernel::StateHasher& h) const noexcept {
  table_.hash_state(h);
  own_entity_.hash_state(h);
  h.u64(stats_.datagrams);
  h.u64(stats_.pdus);
  h.u64(stats_.refused);
  h.u64(stats_.other_exercise);
  h.u64(stats_.own_echoes);
  h.u64(stats_.entity_updates);
  h.u64(stats_.out_of_order);
  h.u64(stats_.siman_not_addressed);
  h.u64(stats_.freezes);
  h.u64(stats_.resumes);
  h.u64(stats_.acks_sent);
  h.u64(stats_.fire_received);
  h.u64(stats_.detonation_received);
  h.u64(stats_.datum_pdus);
  h.u64(stats_.datum_bytes);
  h.u64(stats_.es_sent);
  h.u64(stats_.fire_sent);
  h.u64(stats_.detonation_sent);
  h.u64(frozen_behavior_);
  h.boolean(resume_pending_);
  h.u64(stats_.siman_refused);
  h.u64(next_event_);
  h.u64(stats_.weapon_es_sent);
}

void DisComponent::status(kernel::StatusFigures& out) const noexcept {
  out.add("dis_remote", static_cast<double>(table_.size()), "%.0f");
  out.add("dis_es_sent", static_cast<double>(stats_.es_sent), "%.0f");
}

}  // namespace keel::net::dis
