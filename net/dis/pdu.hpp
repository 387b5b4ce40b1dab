// DIS (IEEE 1278.1) PDU codec: the PDUs Keel sends and reads, as plain structs, with
// encoders and decoders that never allocate, never throw, and are judged by Wireshark's
// DIS dissector (tests/net/dis_tshark_test.cpp).
//
// Versions: DIS 7 (IEEE 1278.1-2012) by default, DIS 6 (1278.1a-1998) by configuration;
// decoders accept 5, 6 and 7 (the layouts used here are identical) and refuse others.
// Layouts (offsets from ../shared/reference/dis.md §1, sizes static_asserted below):
//   header 12, Entity State 144 + 16 N, Fire 96, Detonation 104 + 16 N, Start/Resume 44,
//   Stop/Freeze 40, Acknowledge 32, Set Data / Data 40 + records, Comment 32 + records.
// Encoders: the header length is always the number of bytes written; every pad is zero;
// v6 byte 10 is padding (the status byte is not sent), v7 byte 10 is the PDU status.
// Decoders: one PDU per call, checked against the bytes it was given (decode_pdu() below
// walks a datagram that may bundle several). Variable-length parts (articulation/variable
// parameters, datum records) are returned as views into the caller's buffer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace keel::net::dis {

inline constexpr size_t kMaxPduBytes = 8192;  // MAX_PDU_SIZE_OCTETS

enum class PduType : uint8_t {
  kEntityState = 1,
  kFire = 2,
  kDetonation = 3,
  kStartResume = 13,
  kStopFreeze = 14,
  kAcknowledge = 15,
  kSetData = 19,
  kData = 20,
  kComment = 22,
};
enum class Family : uint8_t { kEntityInfo = 1, kWarfare = 2, kSimulationManagement = 5 };

// Why a PDU was refused. Each has a rejection reason name (reason_name()).
enum class Error : uint8_t {
  kOk = 0,
  kTruncated,       // fewer bytes than the fixed part, or than the header length says
  kLengthMismatch,  // header length disagrees with the PDU's own size or the datagram
  kCountOverrun,    // a record count or datum length runs past the PDU
  kUnknownVersion,  // protocol version not 5, 6 or 7
  kNonFinite,       // NaN or infinity in a position, velocity or orientation
  kUnsupported,     // well-formed header, a PDU type Keel does not decode (skipped)
};
inline constexpr size_t kErrorCount = 7;
// "dis.truncated", "dis.length_mismatch", ... ("" for kOk and kUnsupported).
[[nodiscard]] std::string_view reason_name(Error e) noexcept;

struct EntityId {
  uint16_t site = 0, application = 0, entity = 0;
  friend bool operator==(const EntityId&, const EntityId&) = default;
};
struct EventId {
  uint16_t site = 0, application = 0, event = 0;
  friend bool operator==(const EventId&, const EventId&) = default;
};
inline constexpr uint16_t kAllSites = 0xFFFF, kAllApplications = 0xFFFF, kAllEntities = 0xFFFF;

struct EntityType {
  uint8_t kind = 0, domain = 0;
  uint16_t country = 0;
  uint8_t category = 0, subcategory = 0, specific = 0, extra = 0;
  friend bool operator==(const EntityType&, const EntityType&) = default;
};
struct Vec3f {
  float x = 0, y = 0, z = 0;
};
struct Vec3d {
  double x = 0, y = 0, z = 0;
};
struct EulerF {  // psi, theta, phi (rad), Z-Y-X relative to ECEF
  float psi = 0, theta = 0, phi = 0;
};

struct Header {
  uint8_t version = 7;
  uint8_t exercise = 1;
  uint8_t type = 0;
  uint8_t family = 0;
  uint32_t timestamp = 0;  // see timestamp_from_ns()
  uint16_t length = 0;     // filled by the encoder; checked by the decoder
  uint8_t status = 0;      // v7 PDU status (v6: not sent, decoded as 0)
};

struct DeadReckoning {
  uint8_t algorithm = 4;                 // 1..9, SISO-REF-010 UID 44 (4 = DRM(R,V,W))
  std::array<uint8_t, 15> other{};       // v7: byte 0 = DR parameters type (0 none)
  Vec3f accel_mps2;                      // world (ECEF) frame for DRMs 4, 5; body for 8, 9
  Vec3f ang_vel_rps;                     // body axes p, q, r
};

struct Marking {
  uint8_t charset = 1;          // 1 = ASCII
  std::array<char, 11> chars{};  // NUL-padded
  // Sets from text (truncated at 11, NUL-padded).
  void set(std::string_view s) noexcept;
  [[nodiscard]] std::string_view view() const noexcept;
};

struct EntityState {
  Header header;
  EntityId id;
  uint8_t force_id = 1;  // 1 friendly
  EntityType type;
  EntityType alt_type;
  Vec3f velocity_mps;  // world (ECEF) for DRMs 1-5, body for 6-9
  Vec3d location_m;    // ECEF
  EulerF orientation;
  uint32_t appearance = 0;
  DeadReckoning dr;
  Marking marking;
  uint32_t capabilities = 0;
  uint8_t param_count = 0;                  // variable (v7) / articulation (v6) records
  std::span<const uint8_t> params;          // param_count x 16 bytes (decode: a view)
};

struct MunitionDescriptor {  // v6 Burst Descriptor, v7 Munition Descriptor (16 bytes)
  EntityType munition;
  uint16_t warhead = 0;   // e.g. 1000 HE
  uint16_t fuse = 0;      // e.g. 1000 contact, 2000 timed, 3000 proximity
  uint16_t quantity = 1;
  uint16_t rate = 0;
};

struct Fire {
  Header header;
  EntityId firing, target, munition;  // target 0:0:0 = unknown; munition 0:0:0 = not tracked
  EventId event;
  uint32_t fire_mission = 0;
  Vec3d location_m;  // ECEF
  MunitionDescriptor descriptor;
  Vec3f velocity_mps;  // world
  float range_m = 0;
};

enum class DetonationResult : uint8_t {
  kOther = 0,
  kEntityImpact = 1,
  kEntityProximate = 2,
  kGroundImpact = 3,
  kGroundProximate = 4,
  kDetonation = 5,
  kNone = 6,  // dud
};

struct Detonation {
  Header header;
  EntityId firing, target, munition;  // v7: munition = exploding entity
  EventId event;                      // the Fire PDU's event id
  Vec3f velocity_mps;
  Vec3d location_m;  // ECEF
  MunitionDescriptor descriptor;
  Vec3f location_entity_m;  // relative to the target's body frame
  uint8_t result = 0;       // DetonationResult
  uint8_t param_count = 0;
  std::span<const uint8_t> params;
};

struct ClockTime {
  uint32_t hour = 0;
  uint32_t time_past_hour = 0;  // timestamp units
};

struct StartResume {
  Header header;
  EntityId originating, receiving;
  ClockTime real_world_time, simulation_time;
  uint32_t request_id = 0;
};

struct StopFreeze {
  Header header;
  EntityId originating, receiving;
  ClockTime real_world_time;
  uint8_t reason = 0;           // 0 other, 1 recess, 2 termination, ...
  uint8_t frozen_behavior = 0;  // bit 0 run clock, bit 1 transmit updates, bit 2 process updates
  uint32_t request_id = 0;
};

enum class AckFlag : uint16_t { kCreateEntity = 1, kRemoveEntity = 2, kStartResume = 3, kStopFreeze = 4 };
enum class ResponseFlag : uint16_t { kOther = 0, kAbleToComply = 1, kUnableToComply = 2 };

struct Acknowledge {
  Header header;
  EntityId originating, receiving;
  uint16_t ack_flag = 0;
  uint16_t response_flag = 0;
  uint32_t request_id = 0;
};

// Set Data (19), Data (20) and Comment (22): fixed and variable datum records, checked
// (every datum length, in bits, padded to 64 bits, must fit) and returned as a view.
struct DatumPdu {
  Header header;
  EntityId originating, receiving;
  uint32_t request_id = 0;  // not in Comment
  uint32_t fixed_count = 0;
  uint32_t variable_count = 0;
  std::span<const uint8_t> records;
  uint32_t variable_bytes = 0;  // sum of the variable datums' value bytes (unpadded)
};

inline constexpr size_t kHeaderSize = 12;
inline constexpr size_t kEntityIdSize = 6;
inline constexpr size_t kEntityTypeSize = 8;
inline constexpr size_t kVec3fSize = 12;
inline constexpr size_t kVec3dSize = 24;
inline constexpr size_t kDrSize = 1 + 15 + 2 * kVec3fSize;
inline constexpr size_t kMarkingSize = 12;
inline constexpr size_t kParamSize = 16;
inline constexpr size_t kDescriptorSize = kEntityTypeSize + 4 * 2;
inline constexpr size_t kClockTimeSize = 8;
inline constexpr size_t kEntityStateSize = kHeaderSize + kEntityIdSize + 1 + 1 + 2 * kEntityTypeSize +
                                           kVec3fSize + kVec3dSize + kVec3fSize + 4 + kDrSize +
                                           kMarkingSize + 4;
inline constexpr size_t kFireSize = kHeaderSize + 3 * kEntityIdSize + kEntityIdSize + 4 + kVec3dSize +
                                    kDescriptorSize + kVec3fSize + 4;
inline constexpr size_t kDetonationSize = kHeaderSize + 3 * kEntityIdSize + kEntityIdSize + kVec3fSize +
                                          kVec3dSize + kDescriptorSize + kVec3fSize + 1 + 1 + 2;
inline constexpr size_t kSimanHeaderSize = kHeaderSize + 2 * kEntityIdSize;
inline constexpr size_t kStartResumeSize = kSimanHeaderSize + 2 * kClockTimeSize + 4;
inline constexpr size_t kStopFreezeSize = kSimanHeaderSize + kClockTimeSize + 1 + 1 + 2 + 4;
inline constexpr size_t kAcknowledgeSize = kSimanHeaderSize + 2 + 2 + 4;
inline constexpr size_t kSetDataFixedSize = kSimanHeaderSize + 4 + 4 + 4 + 4;
inline constexpr size_t kCommentFixedSize = kSimanHeaderSize + 4 + 4;
static_assert(kDrSize == 40 && kDescriptorSize == 16);
static_assert(kEntityStateSize == 144, "IEEE 1278.1 Entity State is 144 bytes + 16 N");
static_assert(kFireSize == 96, "Fire PDU is 96 bytes");
static_assert(kDetonationSize == 104, "Detonation PDU is 104 bytes + 16 N");
static_assert(kStartResumeSize == 44 && kStopFreezeSize == 40 && kAcknowledgeSize == 32);
static_assert(kSetDataFixedSize == 40 && kCommentFixedSize == 32);
static_assert(kEntityStateSize + 255 * kParamSize <= kMaxPduBytes);

// Timestamp: time past the hour in units of 3600 s / 2^31, shifted left one bit; the LSB is
// 1 for absolute (synchronised clocks), 0 for relative. Keel sends relative timestamps of
// its simulated time (the kernel never reads the wall clock).
[[nodiscard]] uint32_t timestamp_from_ns(int64_t t_ns, bool absolute) noexcept;
[[nodiscard]] double timestamp_seconds_past_hour(uint32_t ts) noexcept;

// Encoders: write into `out`; return the bytes written (== header length), 0 if `out` is
// too small or a count is inconsistent (params.size() != 16 * param_count). The header's
// type, family and length are set by the encoder; version, exercise, timestamp and status
// come from `header`.
[[nodiscard]] size_t encode(const EntityState& pdu, std::span<uint8_t> out) noexcept;
[[nodiscard]] size_t encode(const Fire& pdu, std::span<uint8_t> out) noexcept;
[[nodiscard]] size_t encode(const Detonation& pdu, std::span<uint8_t> out) noexcept;
[[nodiscard]] size_t encode(const StartResume& pdu, std::span<uint8_t> out) noexcept;
[[nodiscard]] size_t encode(const StopFreeze& pdu, std::span<uint8_t> out) noexcept;
[[nodiscard]] size_t encode(const Acknowledge& pdu, std::span<uint8_t> out) noexcept;

// Header of the PDU at the start of `in` (no type-specific checks).
[[nodiscard]] Error decode_header(std::span<const uint8_t> in, Header& out) noexcept;
// Decoders: `in` must be exactly one PDU (header length == in.size()).
[[nodiscard]] Error decode(std::span<const uint8_t> in, EntityState& out) noexcept;
[[nodiscard]] Error decode(std::span<const uint8_t> in, Fire& out) noexcept;
[[nodiscard]] Error decode(std::span<const uint8_t> in, Detonation& out) noexcept;
[[nodiscard]] Error decode(std::span<const uint8_t> in, StartResume& out) noexcept;
[[nodiscard]] Error decode(std::span<const uint8_t> in, StopFreeze& out) noexcept;
[[nodiscard]] Error decode(std::span<const uint8_t> in, Acknowledge& out) noexcept;
// Set Data, Data (with request id) and Comment (without).
[[nodiscard]] Error decode_datum_pdu(std::span<const uint8_t> in, DatumPdu& out) noexcept;

// Physical bounds on decoded values (docs/decisions/dis-002-wire-trust.md). Finite is not
// enough: a location of 1e308 m overflows every conversion downstream. A PDU outside them is
// refused (dis.out_of_bounds) with the field named.
inline constexpr double kMaxRadiusM = 1.1 * 6378137.0;  // from the Earth's centre (ECEF)
inline constexpr double kMaxSpeedMps = 3000.0;
inline constexpr double kMaxAccelMps2 = 1000.0;         // about 100 g
inline constexpr double kMaxRateRps = 100.0;            // angular velocity, per axis
inline constexpr double kMaxAngleRad = 2.0 * 3.14159265358979323846 + 1e-3;  // Euler angles
// "" when every value is within bounds, else a literal naming the PDU field (<= 47 chars).
[[nodiscard]] std::string_view out_of_bounds_field(const EntityState& p) noexcept;
[[nodiscard]] std::string_view out_of_bounds_field(const Fire& p) noexcept;
[[nodiscard]] std::string_view out_of_bounds_field(const Detonation& p) noexcept;

// One decoded PDU of any supported type.
struct AnyPdu {
  Header header;
  EntityState entity_state;
  Fire fire;
  Detonation detonation;
  StartResume start_resume;
  StopFreeze stop_freeze;
  Acknowledge acknowledge;
  DatumPdu datum;
};

// Splits a datagram into PDUs (DIS 7 allows several per datagram, each sized by its header
// length) and decodes each; calls `on_pdu(Error, const AnyPdu&, std::span<const uint8_t>)`
// per PDU. A datagram whose PDUs do not tile it exactly is refused whole with one
// kTruncated, kLengthMismatch or kUnknownVersion call. Never allocates; `scratch` is reused.
template <typename F>
void decode_datagram(std::span<const uint8_t> datagram, AnyPdu& scratch, F&& on_pdu) noexcept;

// Decodes the single PDU at the start of `in` whose header says `length` bytes.
[[nodiscard]] Error decode_one(std::span<const uint8_t> pdu, AnyPdu& out) noexcept;

// Checks that the PDUs' header lengths tile the datagram exactly (each PDU at least a header
// of a known version). kOk, or the one error that refuses the whole datagram.
[[nodiscard]] Error check_framing(std::span<const uint8_t> datagram, Header& first_bad) noexcept;

template <typename F>
void decode_datagram(std::span<const uint8_t> datagram, AnyPdu& scratch, F&& on_pdu) noexcept {
  // A datagram whose framing is wrong is refused whole: no PDU of it is used.
  if (const Error e = check_framing(datagram, scratch.header); e != Error::kOk) {
    on_pdu(e, scratch, datagram);
    return;
  }
  size_t at = 0;
  while (at < datagram.size()) {
    const uint16_t len = static_cast<uint16_t>((datagram[at + 8] << 8) | datagram[at + 9]);
    const std::span<const uint8_t> one = datagram.subspan(at, len);
    const Error e = decode_one(one, scratch);
    on_pdu(e, scratch, one);
    at += len;
  }
}

}  // namespace keel::net::dis
