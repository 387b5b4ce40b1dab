// Crew messages: the canonical decoded form (CrewMessage) and its byte layouts.
//
// 1. Crew wire v1: the authenticated network form (kControlInput payload; also what
//    scenario stations other than 0 send). Little-endian:
//      off  0  u8  version = 1
//      off  1  u8  type: 1 control, 2 claim, 3 release, 4 heartbeat, 5 assign
//      off  2  u8  station
//      off  3  u8  role: control: the role the input is labelled with; others: kNoRole
//      off  4  u64 counter (freshness, strictly increasing per station)
//      off 12  u8  count
//      off 13  body: control: count x (u8 field id, f64 value)
//                    claim/release: count x (u8 role id)
//                    assign: count x (u8 role id), then u8 target station
//                    heartbeat: count = 0, nothing
//      then    u8  mac_len = 16, then the 16-byte AES-128-CMAC tag
//    The MAC input (kernel/crew/auth.hpp) is built with station, role, counter,
//    data_id = kWireDataId | type, and payload = bytes [0, end of body): every byte before
//    mac_len is authenticated.
// 2. kOrder v1 (scenario/CLI, station 0 only unless bench mode):
//      u8 version=1, u8 station, u8 role (0xFF = none), u8 count, count x (u8 field, f64)
// 3. kClaim v1 (scenario station 0 only unless bench mode):
//      u8 version=1, u8 station, u8 op (2 claim, 3 release, 5 assign), u8 count,
//      count x u8 role, [u8 target station for assign]
// 4. kFault v1: u8 version=1, u8 fault, u8 station: fault 1 = silence that station (the
//    arbiter's), 2 = a non-finite value into the own ship's dynamics (the vehicle's; station 0)
//
// Decoding never allocates; a malformed message is refused with crew.malformed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "kernel/control_fields.hpp"
#include "kernel/crew/auth.hpp"
#include "kernel/crew/roles.hpp"

namespace keel::kernel::crew {

inline constexpr uint8_t kWireVersion = 1;
inline constexpr uint32_t kWireDataId = 0x80000000u;  // | MessageType; CAN ids never set bit 31

enum class MessageType : uint8_t {
  kControl = 1,
  kClaim = 2,
  kRelease = 3,
  kHeartbeat = 4,
  kAssign = 5,
};

struct FieldValue {
  Field field = Field::kRudderDeg;
  double value = 0;
};

// The canonical crew input, whatever carried it (CAN, DDS, scenario).
struct CrewMessage {
  static constexpr size_t kMaxFields = kFieldCount;
  MessageType type = MessageType::kControl;
  StationId station = 0;
  uint8_t role = kNoRole;  // control: the label; claim/release/assign: unused
  uint64_t counter = 0;
  uint8_t count = 0;       // control: fields used
  std::array<FieldValue, kMaxFields> fields{};
  RoleSet roles;           // claim/release/assign
  StationId target = kNoStation;  // assign
};

inline constexpr size_t kWireHeaderBytes = 13;
inline constexpr size_t kWireMaxBytes = kWireHeaderBytes + CrewMessage::kMaxFields * 9 + 1 + 1 + kMacBytes;

enum class DecodeResult : uint8_t { kOk = 0, kMalformed };

// Crew wire v1. decode_wire fills `msg` and points `authenticated`/`mac` into `bytes`;
// it checks structure only (ids, counts, lengths), not the MAC.
[[nodiscard]] DecodeResult decode_wire(std::span<const uint8_t> bytes, CrewMessage& msg,
                                       std::span<const uint8_t>& authenticated,
                                       std::span<const uint8_t>& mac) noexcept;
// Encodes and signs `msg` with `signer` (msg.station must be the signer's station; the
// counter used is msg.counter). Returns bytes written, 0 on failure (buffer too small,
// bad ids, MAC failure).
[[nodiscard]] size_t encode_wire(const CrewMessage& msg, Signer& signer, std::span<uint8_t> out) noexcept;
// The data id a wire message's MAC input uses.
[[nodiscard]] constexpr uint32_t wire_data_id(MessageType t) noexcept {
  return kWireDataId | static_cast<uint32_t>(t);
}

// kOrder v1.
[[nodiscard]] DecodeResult decode_order(std::span<const uint8_t> bytes, CrewMessage& msg) noexcept;
[[nodiscard]] size_t encode_order(const CrewMessage& msg, std::span<uint8_t> out) noexcept;
// kClaim v1.
[[nodiscard]] DecodeResult decode_claim(std::span<const uint8_t> bytes, CrewMessage& msg) noexcept;
[[nodiscard]] size_t encode_claim(const CrewMessage& msg, std::span<uint8_t> out) noexcept;

enum class FaultType : uint8_t { kSilenceStation = 1, kNonFiniteState = 2 };
struct Fault {
  FaultType type = FaultType::kSilenceStation;
  StationId station = 0;
};
[[nodiscard]] DecodeResult decode_fault(std::span<const uint8_t> bytes, Fault& f) noexcept;
[[nodiscard]] size_t encode_fault(const Fault& f, std::span<uint8_t> out) noexcept;

}  // namespace keel::kernel::crew
