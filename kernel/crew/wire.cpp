#include "kernel/crew/wire.hpp"

#include "kernel/le_bytes.hpp"

#include <bit>
#include <cstring>

namespace keel::kernel::crew {
namespace {

using le::get_f64;
using le::get_u64;
using le::put_f64;
using le::put_u64;

bool valid_type(uint8_t t) noexcept { return t >= 1 && t <= 5; }

// Body of control (fields) or claim/release/assign (roles) from `p` with `count` entries.
// Returns bytes consumed, or 0 when malformed / past `end`.
size_t decode_fields(const uint8_t* p, const uint8_t* end, uint8_t count, CrewMessage& msg) noexcept {
  if (count > CrewMessage::kMaxFields) return 0;
  const size_t need = size_t{count} * 9;
  if (static_cast<size_t>(end - p) < need) return 0;
  for (uint8_t i = 0; i < count; ++i) {
    const uint8_t f = p[9 * i];
    if (f >= kFieldCount) return 0;
    msg.fields[i] = {static_cast<Field>(f), get_f64(p + 9 * i + 1)};
  }
  msg.count = count;
  return need;
}
size_t decode_roles(const uint8_t* p, const uint8_t* end, uint8_t count, CrewMessage& msg) noexcept {
  if (count == 0 || count > kRoleCount || static_cast<size_t>(end - p) < count) return 0;
  RoleSet rs;
  for (uint8_t i = 0; i < count; ++i) {
    auto r = role_from_wire(p[i]);
    if (!r) return 0;
    rs.add(*r);
  }
  msg.roles = rs;
  msg.count = count;
  return count;
}
size_t encode_roles(RoleSet rs, uint8_t* p, size_t room) noexcept {
  size_t n = 0;
  for (const auto& ri : kRoles) {
    if (!rs.has(ri.role)) continue;
    if (n >= room) return 0;
    p[n++] = static_cast<uint8_t>(ri.role);
  }
  return n;
}

}  // namespace

DecodeResult decode_wire(std::span<const uint8_t> bytes, CrewMessage& msg,
                         std::span<const uint8_t>& authenticated, std::span<const uint8_t>& mac) noexcept {
  if (bytes.size() < kWireHeaderBytes + 1 + kMacBytes) return DecodeResult::kMalformed;
  const uint8_t* p = bytes.data();
  const uint8_t* end = p + bytes.size();
  if (p[0] != kWireVersion || !valid_type(p[1])) return DecodeResult::kMalformed;
  msg = CrewMessage{};
  msg.type = static_cast<MessageType>(p[1]);
  msg.station = p[2];
  msg.role = p[3];
  msg.counter = get_u64(p + 4);
  const uint8_t count = p[12];
  const uint8_t* body = p + kWireHeaderBytes;
  size_t used = 0;
  switch (msg.type) {
    case MessageType::kControl:
      if (count == 0) return DecodeResult::kMalformed;
      used = decode_fields(body, end, count, msg);
      if (used == 0) return DecodeResult::kMalformed;
      break;
    case MessageType::kClaim:
    case MessageType::kRelease:
      if (msg.role != kNoRole) return DecodeResult::kMalformed;
      used = decode_roles(body, end, count, msg);
      if (used == 0) return DecodeResult::kMalformed;
      break;
    case MessageType::kAssign:
      if (msg.role != kNoRole) return DecodeResult::kMalformed;
      used = decode_roles(body, end, count, msg);
      if (used == 0 || body + used >= end) return DecodeResult::kMalformed;
      msg.target = body[used];
      ++used;
      break;
    case MessageType::kHeartbeat:
      if (count != 0 || msg.role != kNoRole) return DecodeResult::kMalformed;
      break;
  }
  const uint8_t* tail = body + used;
  if (static_cast<size_t>(end - tail) != 1 + kMacBytes || tail[0] != kMacBytes) {
    return DecodeResult::kMalformed;
  }
  authenticated = std::span<const uint8_t>(p, static_cast<size_t>(tail - p));
  mac = std::span<const uint8_t>(tail + 1, kMacBytes);
  return DecodeResult::kOk;
}

size_t encode_wire(const CrewMessage& msg, Signer& signer, std::span<uint8_t> out) noexcept {
  if (out.size() < kWireMaxBytes || msg.station != signer.station()) return 0;
  uint8_t* p = out.data();
  p[0] = kWireVersion;
  p[1] = static_cast<uint8_t>(msg.type);
  p[2] = msg.station;
  const bool control = msg.type == MessageType::kControl;
  p[3] = control ? msg.role : kNoRole;
  put_u64(p + 4, msg.counter);
  uint8_t* body = p + kWireHeaderBytes;
  size_t used = 0;
  uint8_t count = 0;
  switch (msg.type) {
    case MessageType::kControl:
      if (msg.count == 0 || msg.count > CrewMessage::kMaxFields) return 0;
      for (uint8_t i = 0; i < msg.count; ++i) {
        body[9 * i] = static_cast<uint8_t>(msg.fields[i].field);
        put_f64(body + 9 * i + 1, msg.fields[i].value);
      }
      count = msg.count;
      used = size_t{count} * 9;
      break;
    case MessageType::kClaim:
    case MessageType::kRelease:
    case MessageType::kAssign:
      used = encode_roles(msg.roles, body, kRoleCount);
      if (used == 0) return 0;
      count = static_cast<uint8_t>(used);
      if (msg.type == MessageType::kAssign) body[used++] = msg.target;
      break;
    case MessageType::kHeartbeat:
      break;
  }
  p[12] = count;
  const size_t auth_len = kWireHeaderBytes + used;
  p[auth_len] = kMacBytes;
  MacTag tag{};
  if (!signer.mac_full(p[3], wire_data_id(msg.type), msg.counter,
                       std::span<const uint8_t>(p, auth_len), tag)) {
    return 0;
  }
  std::memcpy(p + auth_len + 1, tag.data(), kMacBytes);
  return auth_len + 1 + kMacBytes;
}

DecodeResult decode_order(std::span<const uint8_t> bytes, CrewMessage& msg) noexcept {
  if (bytes.size() < 4 || bytes[0] != 1) return DecodeResult::kMalformed;
  msg = CrewMessage{};
  msg.type = MessageType::kControl;
  msg.station = bytes[1];
  msg.role = bytes[2];
  const uint8_t count = bytes[3];
  if (count == 0 || bytes.size() != 4 + size_t{count} * 9) return DecodeResult::kMalformed;
  if (decode_fields(bytes.data() + 4, bytes.data() + bytes.size(), count, msg) == 0) {
    return DecodeResult::kMalformed;
  }
  return DecodeResult::kOk;
}

size_t encode_order(const CrewMessage& msg, std::span<uint8_t> out) noexcept {
  const size_t n = 4 + size_t{msg.count} * 9;
  if (msg.count == 0 || msg.count > CrewMessage::kMaxFields || out.size() < n) return 0;
  out[0] = 1;
  out[1] = msg.station;
  out[2] = msg.role;
  out[3] = msg.count;
  for (uint8_t i = 0; i < msg.count; ++i) {
    out[4 + 9 * size_t{i}] = static_cast<uint8_t>(msg.fields[i].field);
    put_f64(out.data() + 5 + 9 * size_t{i}, msg.fields[i].value);
  }
  return n;
}

DecodeResult decode_claim(std::span<const uint8_t> bytes, CrewMessage& msg) noexcept {
  if (bytes.size() < 4 || bytes[0] != 1) return DecodeResult::kMalformed;
  msg = CrewMessage{};
  const uint8_t op = bytes[2];
  if (op != 2 && op != 3 && op != 5) return DecodeResult::kMalformed;
  msg.type = static_cast<MessageType>(op);
  msg.station = bytes[1];
  const uint8_t count = bytes[3];
  const size_t need = 4 + size_t{count} + (msg.type == MessageType::kAssign ? 1 : 0);
  if (bytes.size() != need) return DecodeResult::kMalformed;
  if (decode_roles(bytes.data() + 4, bytes.data() + bytes.size(), count, msg) == 0) {
    return DecodeResult::kMalformed;
  }
  if (msg.type == MessageType::kAssign) msg.target = bytes[4 + count];
  return DecodeResult::kOk;
}

size_t encode_claim(const CrewMessage& msg, std::span<uint8_t> out) noexcept {
  if (msg.type != MessageType::kClaim && msg.type != MessageType::kRelease &&
      msg.type != MessageType::kAssign) {
    return 0;
  }
  if (out.size() < 5 + kRoleCount) return 0;
  out[0] = 1;
  out[1] = msg.station;
  out[2] = static_cast<uint8_t>(msg.type);
  const size_t n = encode_roles(msg.roles, out.data() + 4, kRoleCount);
  if (n == 0) return 0;
  out[3] = static_cast<uint8_t>(n);
  size_t used = 4 + n;
  if (msg.type == MessageType::kAssign) out[used++] = msg.target;
  return used;
}

DecodeResult decode_fault(std::span<const uint8_t> bytes, Fault& f) noexcept {
  if (bytes.size() != 3 || bytes[0] != 1 || (bytes[1] != 1 && bytes[1] != 2)) return DecodeResult::kMalformed;
  f.type = static_cast<FaultType>(bytes[1]);
  f.station = bytes[2];
  return DecodeResult::kOk;
}

size_t encode_fault(const Fault& f, std::span<uint8_t> out) noexcept {
  if (out.size() < 3) return 0;
  out[0] = 1;
  out[1] = static_cast<uint8_t>(f.type);
  out[2] = f.station;
  return 3;
}

}  // namespace keel::kernel::crew
