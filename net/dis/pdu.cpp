// DIS PDU codec (see pdu.hpp).
#include "net/dis/pdu.hpp"

#include <cmath>

#include "net/dis/wire.hpp"

namespace keel::net::dis {

std::string_view reason_name(Error e) noexcept {
  switch (e) {
    case Error::kTruncated: return "dis.truncated";
    case Error::kLengthMismatch: return "dis.length_mismatch";
    case Error::kCountOverrun: return "dis.count_overrun";
    case Error::kUnknownVersion: return "dis.unknown_version";
    case Error::kNonFinite: return "dis.non_finite";
    case Error::kOk:
    case Error::kUnsupported: break;
  }
  return "";
}

void Marking::set(std::string_view s) noexcept {
  chars.fill('\0');
  for (size_t i = 0; i < s.size() && i < chars.size(); ++i) chars[i] = s[i];
}

std::string_view Marking::view() const noexcept {
  size_t n = 0;
  while (n < chars.size() && chars[n] != '\0') ++n;
  return {chars.data(), n};
}

uint32_t timestamp_from_ns(int64_t t_ns, bool absolute) noexcept {
  constexpr int64_t kHourNs = 3'600'000'000'000;
  int64_t past = t_ns % kHourNs;
  if (past < 0) past += kHourNs;
  // past < 3.6e12 < 2^53 and 2^31 is a power of two: the product is exact; one rounding in
  // the division, then floor. Units of 3600 s / 2^31 (~1.676 us).
  const double units = std::floor(static_cast<double>(past) * 2147483648.0 / static_cast<double>(kHourNs));
  uint32_t u = static_cast<uint32_t>(units);
  if (u > 0x7FFFFFFFu) u = 0x7FFFFFFFu;
  return (u << 1) | (absolute ? 1u : 0u);
}

double timestamp_seconds_past_hour(uint32_t ts) noexcept {
  return static_cast<double>(ts >> 1) * 3600.0 / 2147483648.0;
}

namespace {

// ---- writing ---------------------------------------------------------------------------

void put_header(Writer& w, const Header& h, PduType type, Family family) noexcept {
  w.u8(h.version);
  w.u8(h.exercise);
  w.u8(static_cast<uint8_t>(type));
  w.u8(static_cast<uint8_t>(family));
  w.u32(h.timestamp);
  w.u16(0);  // length, patched once known
  if (h.version >= 7) {
    w.u8(h.status);
    w.u8(0);
  } else {
    w.u16(0);
  }
}
void put(Writer& w, const EntityId& id) noexcept {
  w.u16(id.site);
  w.u16(id.application);
  w.u16(id.entity);
}
void put(Writer& w, const EventId& id) noexcept {
  w.u16(id.site);
  w.u16(id.application);
  w.u16(id.event);
}
void put(Writer& w, const EntityType& t) noexcept {
  w.u8(t.kind);
  w.u8(t.domain);
  w.u16(t.country);
  w.u8(t.category);
  w.u8(t.subcategory);
  w.u8(t.specific);
  w.u8(t.extra);
}
void put(Writer& w, const Vec3f& v) noexcept {
  w.f32(v.x);
  w.f32(v.y);
  w.f32(v.z);
}
void put(Writer& w, const Vec3d& v) noexcept {
  w.f64(v.x);
  w.f64(v.y);
  w.f64(v.z);
}
void put(Writer& w, const MunitionDescriptor& d) noexcept {
  put(w, d.munition);
  w.u16(d.warhead);
  w.u16(d.fuse);
  w.u16(d.quantity);
  w.u16(d.rate);
}
void put(Writer& w, const ClockTime& c) noexcept {
  w.u32(c.hour);
  w.u32(c.time_past_hour);
}

size_t finish(Writer& w, size_t expected) noexcept {
  if (!w.ok() || w.pos() != expected || expected > kMaxPduBytes) return 0;
  w.patch_u16(8, static_cast<uint16_t>(expected));
  return w.ok() ? expected : 0;
}

// ---- reading ---------------------------------------------------------------------------

void get(Reader& r, EntityId& id) noexcept {
  id.site = r.u16();
  id.application = r.u16();
  id.entity = r.u16();
}
void get(Reader& r, EventId& id) noexcept {
  id.site = r.u16();
  id.application = r.u16();
  id.event = r.u16();
}
void get(Reader& r, EntityType& t) noexcept {
  t.kind = r.u8();
  t.domain = r.u8();
  t.country = r.u16();
  t.category = r.u8();
  t.subcategory = r.u8();
  t.specific = r.u8();
  t.extra = r.u8();
}
void get(Reader& r, Vec3f& v) noexcept {
  v.x = r.f32();
  v.y = r.f32();
  v.z = r.f32();
}
void get(Reader& r, Vec3d& v) noexcept {
  v.x = r.f64();
  v.y = r.f64();
  v.z = r.f64();
}
void get(Reader& r, MunitionDescriptor& d) noexcept {
  get(r, d.munition);
  d.warhead = r.u16();
  d.fuse = r.u16();
  d.quantity = r.u16();
  d.rate = r.u16();
}
void get(Reader& r, ClockTime& c) noexcept {
  c.hour = r.u32();
  c.time_past_hour = r.u32();
}

bool finite(const Vec3f& v) noexcept { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const Vec3d& v) noexcept { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Common start of a type decoder: header, version, and the fixed part present.
Error begin(std::span<const uint8_t> in, size_t fixed, Header& h, Reader& r) noexcept {
  const Error e = decode_header(in, h);
  if (e != Error::kOk) return e;
  if (h.length != in.size()) return in.size() < h.length ? Error::kTruncated : Error::kLengthMismatch;
  if (in.size() < fixed) return Error::kTruncated;
  r.skip(kHeaderSize);
  return Error::kOk;
}

}  // namespace

Error decode_header(std::span<const uint8_t> in, Header& h) noexcept {
  if (in.size() < kHeaderSize) return Error::kTruncated;
  Reader r(in);
  h.version = r.u8();
  h.exercise = r.u8();
  h.type = r.u8();
  h.family = r.u8();
  h.timestamp = r.u32();
  h.length = r.u16();
  h.status = h.version >= 7 ? r.u8() : 0;
  if (h.version < 5 || h.version > 7) return Error::kUnknownVersion;
  return Error::kOk;
}

// ---- Entity State ----------------------------------------------------------------------

// The fixed part is written and read with unchecked cursors after one size check (the
// PDU every entity sends every few seconds, and every remote entity's: make bench).
template <typename W>
void put_es_vec(W& w, const Vec3f& v) noexcept {
  w.f32(v.x);
  w.f32(v.y);
  w.f32(v.z);
}
template <typename R>
void get_es_vec(R& r, Vec3f& v) noexcept {
  v.x = r.f32();
  v.y = r.f32();
  v.z = r.f32();
}

size_t encode(const EntityState& p, std::span<uint8_t> out) noexcept {
  if (p.params.size() != kParamSize * p.param_count) return 0;
  const size_t size = kEntityStateSize + kParamSize * p.param_count;
  if (out.size() < size || size > kMaxPduBytes) return 0;
  RawWriter w(out.data());
  const Header& h = p.header;
  w.u8(h.version);
  w.u8(h.exercise);
  w.u8(static_cast<uint8_t>(PduType::kEntityState));
  w.u8(static_cast<uint8_t>(Family::kEntityInfo));
  w.u32(h.timestamp);
  w.u16(static_cast<uint16_t>(size));
  if (h.version >= 7) {
    w.u8(h.status);
    w.u8(0);
  } else {
    w.u16(0);
  }
  w.u16(p.id.site);
  w.u16(p.id.application);
  w.u16(p.id.entity);
  w.u8(p.force_id);
  w.u8(p.param_count);
  for (const EntityType* t : {&p.type, &p.alt_type}) {
    w.u8(t->kind);
    w.u8(t->domain);
    w.u16(t->country);
    w.u8(t->category);
    w.u8(t->subcategory);
    w.u8(t->specific);
    w.u8(t->extra);
  }
  put_es_vec(w, p.velocity_mps);
  w.f64(p.location_m.x);
  w.f64(p.location_m.y);
  w.f64(p.location_m.z);
  w.f32(p.orientation.psi);
  w.f32(p.orientation.theta);
  w.f32(p.orientation.phi);
  w.u32(p.appearance);
  w.u8(p.dr.algorithm);
  w.bytes(p.dr.other.data(), p.dr.other.size());
  put_es_vec(w, p.dr.accel_mps2);
  put_es_vec(w, p.dr.ang_vel_rps);
  w.u8(p.marking.charset);
  const std::string_view m = p.marking.view();  // NUL-padded: nothing after the first NUL
  w.bytes(reinterpret_cast<const uint8_t*>(m.data()), m.size());
  w.zeros(p.marking.chars.size() - m.size());
  w.u32(p.capabilities);
  w.bytes(p.params.data(), p.params.size());
  return w.at() == out.data() + size ? size : 0;
}

Error decode(std::span<const uint8_t> in, EntityState& p) noexcept {
  Reader checked(in);
  if (const Error e = begin(in, kEntityStateSize, p.header, checked); e != Error::kOk) return e;
  RawReader r(in.data() + kHeaderSize);  // begin(): in.size() >= kEntityStateSize
  p.id.site = r.u16();
  p.id.application = r.u16();
  p.id.entity = r.u16();
  p.force_id = r.u8();
  p.param_count = r.u8();
  for (EntityType* t : {&p.type, &p.alt_type}) {
    t->kind = r.u8();
    t->domain = r.u8();
    t->country = r.u16();
    t->category = r.u8();
    t->subcategory = r.u8();
    t->specific = r.u8();
    t->extra = r.u8();
  }
  get_es_vec(r, p.velocity_mps);
  p.location_m.x = r.f64();
  p.location_m.y = r.f64();
  p.location_m.z = r.f64();
  p.orientation.psi = r.f32();
  p.orientation.theta = r.f32();
  p.orientation.phi = r.f32();
  p.appearance = r.u32();
  p.dr.algorithm = r.u8();
  r.bytes(p.dr.other.data(), p.dr.other.size());
  get_es_vec(r, p.dr.accel_mps2);
  get_es_vec(r, p.dr.ang_vel_rps);
  p.marking.charset = r.u8();
  r.bytes(reinterpret_cast<uint8_t*>(p.marking.chars.data()), p.marking.chars.size());
  p.capabilities = r.u32();
  const size_t fixed = static_cast<size_t>(r.at() - in.data());
  const size_t params = kParamSize * p.param_count;
  if (in.size() - fixed < params) return Error::kCountOverrun;
  if (in.size() - fixed > params) return Error::kLengthMismatch;
  p.params = in.subspan(fixed, params);
  if (!finite(p.location_m) || !finite(p.velocity_mps) || !std::isfinite(p.orientation.psi) ||
      !std::isfinite(p.orientation.theta) || !std::isfinite(p.orientation.phi) ||
      !finite(p.dr.accel_mps2) || !finite(p.dr.ang_vel_rps)) {
    return Error::kNonFinite;
  }
  return Error::kOk;
}

// ---- Fire ------------------------------------------------------------------------------

size_t encode(const Fire& p, std::span<uint8_t> out) noexcept {
  Writer w(out);
  Header h = p.header;
  if (h.version >= 7) h.status &= static_cast<uint8_t>(~0x10u);  // FTI = 0: munition
  put_header(w, h, PduType::kFire, Family::kWarfare);
  put(w, p.firing);
  put(w, p.target);
  put(w, p.munition);
  put(w, p.event);
  w.u32(p.fire_mission);
  put(w, p.location_m);
  put(w, p.descriptor);
  put(w, p.velocity_mps);
  w.f32(p.range_m);
  return finish(w, kFireSize);
}

Error decode(std::span<const uint8_t> in, Fire& p) noexcept {
  Reader r(in);
  if (const Error e = begin(in, kFireSize, p.header, r); e != Error::kOk) return e;
  if (in.size() != kFireSize) return Error::kLengthMismatch;
  get(r, p.firing);
  get(r, p.target);
  get(r, p.munition);
  get(r, p.event);
  p.fire_mission = r.u32();
  get(r, p.location_m);
  get(r, p.descriptor);
  get(r, p.velocity_mps);
  p.range_m = r.f32();
  if (!r.ok()) return Error::kTruncated;
  if (!finite(p.location_m) || !finite(p.velocity_mps) || !std::isfinite(p.range_m)) return Error::kNonFinite;
  return Error::kOk;
}

// ---- Detonation ------------------------------------------------------------------------

size_t encode(const Detonation& p, std::span<uint8_t> out) noexcept {
  if (p.params.size() != kParamSize * p.param_count) return 0;
  Writer w(out);
  Header h = p.header;
  if (h.version >= 7) h.status &= static_cast<uint8_t>(~0x30u);  // DTI = 0: munition
  put_header(w, h, PduType::kDetonation, Family::kWarfare);
  put(w, p.firing);
  put(w, p.target);
  put(w, p.munition);
  put(w, p.event);
  put(w, p.velocity_mps);
  put(w, p.location_m);
  put(w, p.descriptor);
  put(w, p.location_entity_m);
  w.u8(p.result);
  w.u8(p.param_count);
  w.u16(0);
  w.bytes(p.params.data(), p.params.size());
  return finish(w, kDetonationSize + p.params.size());
}

Error decode(std::span<const uint8_t> in, Detonation& p) noexcept {
  Reader r(in);
  if (const Error e = begin(in, kDetonationSize, p.header, r); e != Error::kOk) return e;
  get(r, p.firing);
  get(r, p.target);
  get(r, p.munition);
  get(r, p.event);
  get(r, p.velocity_mps);
  get(r, p.location_m);
  get(r, p.descriptor);
  get(r, p.location_entity_m);
  p.result = r.u8();
  p.param_count = r.u8();
  r.skip(2);
  const size_t params = kParamSize * p.param_count;
  if (r.remaining() < params) return Error::kCountOverrun;
  if (r.remaining() > params) return Error::kLengthMismatch;
  p.params = r.view(params);
  if (!r.ok()) return Error::kTruncated;
  if (!finite(p.location_m) || !finite(p.velocity_mps) || !finite(p.location_entity_m)) return Error::kNonFinite;
  return Error::kOk;
}

// ---- Simulation management -------------------------------------------------------------

size_t encode(const StartResume& p, std::span<uint8_t> out) noexcept {
  Writer w(out);
  put_header(w, p.header, PduType::kStartResume, Family::kSimulationManagement);
  put(w, p.originating);
  put(w, p.receiving);
  put(w, p.real_world_time);
  put(w, p.simulation_time);
  w.u32(p.request_id);
  return finish(w, kStartResumeSize);
}

Error decode(std::span<const uint8_t> in, StartResume& p) noexcept {
  Reader r(in);
  if (const Error e = begin(in, kStartResumeSize, p.header, r); e != Error::kOk) return e;
  if (in.size() != kStartResumeSize) return Error::kLengthMismatch;
  get(r, p.originating);
  get(r, p.receiving);
  get(r, p.real_world_time);
  get(r, p.simulation_time);
  p.request_id = r.u32();
  return r.ok() ? Error::kOk : Error::kTruncated;
}

size_t encode(const StopFreeze& p, std::span<uint8_t> out) noexcept {
  Writer w(out);
  put_header(w, p.header, PduType::kStopFreeze, Family::kSimulationManagement);
  put(w, p.originating);
  put(w, p.receiving);
  put(w, p.real_world_time);
  w.u8(p.reason);
  w.u8(p.frozen_behavior);
  w.u16(0);
  w.u32(p.request_id);
  return finish(w, kStopFreezeSize);
}

Error decode(std::span<const uint8_t> in, StopFreeze& p) noexcept {
  Reader r(in);
  if (const Error e = begin(in, kStopFreezeSize, p.header, r); e != Error::kOk) return e;
  if (in.size() != kStopFreezeSize) return Error::kLengthMismatch;
  get(r, p.originating);
  get(r, p.receiving);
  get(r, p.real_world_time);
  p.reason = r.u8();
  p.frozen_behavior = r.u8();
  r.skip(2);
  p.request_id = r.u32();
  return r.ok() ? Error::kOk : Error::kTruncated;
}

size_t encode(const Acknowledge& p, std::span<uint8_t> out) noexcept {
  Writer w(out);
  put_header(w, p.header, PduType::kAcknowledge, Family::kSimulationManagement);
  put(w, p.originating);
  put(w, p.receiving);
  w.u16(p.ack_flag);
  w.u16(p.response_flag);
  w.u32(p.request_id);
  return finish(w, kAcknowledgeSize);
}

Error decode(std::span<const uint8_t> in, Acknowledge& p) noexcept {
  Reader r(in);
  if (const Error e = begin(in, kAcknowledgeSize, p.header, r); e != Error::kOk) return e;
  if (in.size() != kAcknowledgeSize) return Error::kLengthMismatch;
  get(r, p.originating);
  get(r, p.receiving);
  p.ack_flag = r.u16();
  p.response_flag = r.u16();
  p.request_id = r.u32();
  return r.ok() ? Error::kOk : Error::kTruncated;
}

Error decode_datum_pdu(std::span<const uint8_t> in, DatumPdu& p) noexcept {
  Header h;
  if (const Error e = decode_header(in, h); e != Error::kOk) return e;
  const bool comment = h.type == static_cast<uint8_t>(PduType::kComment);
  Reader r(in);
  if (const Error e = begin(in, comment ? kCommentFixedSize : kSetDataFixedSize, p.header, r); e != Error::kOk) {
    return e;
  }
  get(r, p.originating);
  get(r, p.receiving);
  p.request_id = 0;
  if (!comment) {
    p.request_id = r.u32();
    r.skip(4);  // padding
  }
  p.fixed_count = r.u32();
  p.variable_count = r.u32();
  const size_t records_at = r.pos();
  // Fixed datums: id u32 + value u32.
  if (p.fixed_count > r.remaining() / 8) return Error::kCountOverrun;
  r.skip(static_cast<size_t>(p.fixed_count) * 8);
  // Variable datums: id u32, length in bits u32, value padded to 64 bits.
  p.variable_bytes = 0;
  for (uint32_t i = 0; i < p.variable_count; ++i) {
    if (r.remaining() < 8) return Error::kCountOverrun;
    (void)r.u32();
    const uint32_t bits = r.u32();
    const uint64_t bytes = (static_cast<uint64_t>(bits) + 7) / 8;
    const uint64_t padded = (bytes + 7) / 8 * 8;
    if (padded > r.remaining()) return Error::kCountOverrun;
    r.skip(static_cast<size_t>(padded));
    p.variable_bytes += static_cast<uint32_t>(bytes);
  }
  if (r.remaining() != 0) return Error::kLengthMismatch;
  p.records = in.subspan(records_at);
  return r.ok() ? Error::kOk : Error::kTruncated;
}

namespace {
double norm(const Vec3d& v) noexcept { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
double norm(const Vec3f& v) noexcept {
  const double x = static_cast<double>(v.x), y = static_cast<double>(v.y), z = static_cast<double>(v.z);
  return std::sqrt(x * x + y * y + z * z);
}
bool rate_ok(const Vec3f& w) noexcept {
  return std::fabs(static_cast<double>(w.x)) <= kMaxRateRps && std::fabs(static_cast<double>(w.y)) <= kMaxRateRps &&
         std::fabs(static_cast<double>(w.z)) <= kMaxRateRps;
}
bool angle_ok(float a) noexcept { return std::fabs(static_cast<double>(a)) <= kMaxAngleRad; }
}  // namespace

// `!(x <= bound)` so that NaN (already refused by the decoder) is out of bounds here too.
std::string_view out_of_bounds_field(const EntityState& p) noexcept {
  if (!(norm(p.location_m) <= kMaxRadiusM)) return "ES location: beyond 1.1 Earth radii";
  if (!(norm(p.velocity_mps) <= kMaxSpeedMps)) return "ES linear velocity: faster than 3 km/s";
  if (!(norm(p.dr.accel_mps2) <= kMaxAccelMps2)) return "ES DR linear acceleration: over 1000 m/s2";
  if (!rate_ok(p.dr.ang_vel_rps)) return "ES DR angular velocity: over 100 rad/s";
  if (!angle_ok(p.orientation.psi) || !angle_ok(p.orientation.theta) || !angle_ok(p.orientation.phi)) {
    return "ES orientation: an angle beyond 2 pi rad";
  }
  return "";
}

std::string_view out_of_bounds_field(const Fire& p) noexcept {
  if (!(norm(p.location_m) <= kMaxRadiusM)) return "Fire location: beyond 1.1 Earth radii";
  if (!(norm(p.velocity_mps) <= kMaxSpeedMps)) return "Fire velocity: faster than 3 km/s";
  if (!(std::fabs(static_cast<double>(p.range_m)) <= kMaxRadiusM)) return "Fire range: beyond 1.1 Earth radii";
  return "";
}

std::string_view out_of_bounds_field(const Detonation& p) noexcept {
  if (!(norm(p.location_m) <= kMaxRadiusM)) return "Detonation location: beyond 1.1 Earth radii";
  if (!(norm(p.velocity_mps) <= kMaxSpeedMps)) return "Detonation velocity: faster than 3 km/s";
  if (!(norm(p.location_entity_m) <= kMaxRadiusM)) return "Detonation entity location: > 1.1 Earth radii";
  return "";
}

Error check_framing(std::span<const uint8_t> d, Header& h) noexcept {
  size_t at = 0;
  do {
    const Error e = decode_header(d.subspan(at), h);
    // After the first PDU, bytes that do not start with a header of a known version are
    // trailing bytes (the first PDU's header length is shorter than the datagram), not a
    // second PDU of an unknown version.
    if (e != Error::kOk) return at > 0 ? Error::kLengthMismatch : e;
    if (h.length < kHeaderSize) return Error::kLengthMismatch;
    if (h.length > d.size() - at) return Error::kTruncated;
    at += h.length;
  } while (at < d.size());
  return Error::kOk;
}

Error decode_one(std::span<const uint8_t> pdu, AnyPdu& out) noexcept {
  const Error e = decode_header(pdu, out.header);
  if (e != Error::kOk) return e;
  switch (static_cast<PduType>(out.header.type)) {
    case PduType::kEntityState: return decode(pdu, out.entity_state);
    case PduType::kFire: return decode(pdu, out.fire);
    case PduType::kDetonation: return decode(pdu, out.detonation);
    case PduType::kStartResume: return decode(pdu, out.start_resume);
    case PduType::kStopFreeze: return decode(pdu, out.stop_freeze);
    case PduType::kAcknowledge: return decode(pdu, out.acknowledge);
    case PduType::kSetData:
    case PduType::kData:
    case PduType::kComment: return decode_datum_pdu(pdu, out.datum);
  }
  return Error::kUnsupported;
}

}  // namespace keel::net::dis
