// Keel's CAN frame: the one frame type outside hal/ (nothing else includes <linux/can.h>).
//
// A CanFrame holds a classic (0..8 bytes) or FD (0..64 bytes) data frame, a remote
// request, or an error frame. The identifier carries no flag bits; the flags say what it
// is. Error frames keep the SocketCAN error encoding (error class bits in `id`, details
// in data[0..7], linux/can/error.h) so a candump log means the same thing in Keel, in
// candump and in canplayer; hal/can/socketcan_port.cpp static_asserts the values match.
//
// Wire layout of a kernel::InputKind::kCanFrame input (little-endian, 8 + len bytes):
//   u32 id, u8 len, u8 flags, u16 reserved (0), len data bytes
// This is what the input log records and what panels_can decodes in the kernel thread.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace keel::hal {

enum CanFlag : uint8_t {
  kCanExtended = 0x01,  // 29-bit identifier
  kCanRemote = 0x02,    // remote transmission request (classic only)
  kCanError = 0x04,     // error frame: id holds the error class bits
  kCanFd = 0x08,        // CAN FD frame
  kCanBrs = 0x10,       // FD bit rate switch
  kCanEsi = 0x20,       // FD error state indicator
  // An error frame that came through a remote bridge (a cannelloni peer): it reports the
  // remote bus as the peer says, unauthenticated, so it is advisory and never drives
  // Keel's own bus state or bus-off alarm (issue 15, item 11). Only on error frames.
  kCanBridged = 0x40,
};
inline constexpr uint8_t kCanKnownFlags = 0x7F;

inline constexpr uint32_t kCanSffMask = 0x7FFU;
inline constexpr uint32_t kCanEffMask = 0x1FFFFFFFU;
inline constexpr size_t kCanMaxLen = 8;
inline constexpr size_t kCanFdMaxLen = 64;

// Error classes (linux/can/error.h CAN_ERR_*), set in `id` of an error frame.
enum CanErrorClass : uint32_t {
  kCanErrTxTimeout = 0x001,
  kCanErrLostArb = 0x002,
  kCanErrController = 0x004,  // data[1]: controller status below
  kCanErrProtocol = 0x008,
  kCanErrTransceiver = 0x010,
  kCanErrNoAck = 0x020,
  kCanErrBusOff = 0x040,
  kCanErrBusError = 0x080,
  kCanErrRestarted = 0x100,
  kCanErrCounters = 0x200,  // data[6] tx error counter, data[7] rx error counter
};
// data[1] of a controller error (CAN_ERR_CRTL_*).
enum CanCtrlStatus : uint8_t {
  kCanCtrlRxOverflow = 0x01,
  kCanCtrlTxOverflow = 0x02,
  kCanCtrlRxWarning = 0x04,
  kCanCtrlTxWarning = 0x08,
  kCanCtrlRxPassive = 0x10,
  kCanCtrlTxPassive = 0x20,
  kCanCtrlActive = 0x40,
};

struct CanFrame {
  uint32_t id = 0;    // 11- or 29-bit identifier, or error class bits (kCanError)
  uint8_t len = 0;    // payload bytes
  uint8_t flags = 0;  // CanFlag bits
  uint8_t reserved0 = 0;
  uint8_t reserved1 = 0;
  std::array<uint8_t, kCanFdMaxLen> data{};

  [[nodiscard]] bool extended() const noexcept { return (flags & kCanExtended) != 0; }
  [[nodiscard]] bool fd() const noexcept { return (flags & kCanFd) != 0; }
  [[nodiscard]] bool error() const noexcept { return (flags & kCanError) != 0; }
  [[nodiscard]] bool remote() const noexcept { return (flags & kCanRemote) != 0; }
  [[nodiscard]] bool bridged() const noexcept { return (flags & kCanBridged) != 0; }
  [[nodiscard]] std::span<const uint8_t> payload() const noexcept { return {data.data(), len}; }
};

// A received frame with its receive time (CLOCK_REALTIME ns: the kernel's socket
// timestamp when the backend has one, else the time the I/O thread read it).
struct RxFrame {
  CanFrame frame;
  int64_t rx_time_ns = 0;
};

inline constexpr size_t kCanWireHeader = 8;
inline constexpr size_t kCanWireMax = kCanWireHeader + kCanFdMaxLen;

// Valid FD payload lengths: 0..8, 12, 16, 20, 24, 32, 48, 64.
constexpr bool valid_fd_len(size_t len) noexcept {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}
// DLC code (0..15) for an FD length, and back (ISO 11898-1).
constexpr uint8_t fd_len_to_dlc(size_t len) noexcept {
  if (len <= 8) return static_cast<uint8_t>(len);
  if (len <= 12) return 9;
  if (len <= 16) return 10;
  if (len <= 20) return 11;
  if (len <= 24) return 12;
  if (len <= 32) return 13;
  if (len <= 48) return 14;
  return 15;
}
constexpr uint8_t fd_dlc_to_len(uint8_t dlc) noexcept {
  constexpr uint8_t kLens[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  return kLens[dlc & 0x0F];
}

// True when the frame is well formed (id fits its format, length fits its kind).
constexpr bool valid(const CanFrame& f) noexcept {
  if ((f.flags & ~kCanKnownFlags) != 0) return false;
  if ((f.flags & kCanBridged) != 0 && !f.error()) return false;
  if (f.error()) return f.len == kCanMaxLen && (f.id & ~kCanEffMask) == 0 && !f.fd();
  if ((f.id & ~(f.extended() ? kCanEffMask : kCanSffMask)) != 0) return false;
  if (f.fd()) return !f.remote() && valid_fd_len(f.len);
  if ((f.flags & (kCanBrs | kCanEsi)) != 0) return false;
  return f.len <= kCanMaxLen;
}

// Serialises `f` into `out` (at least kCanWireMax bytes). Returns the bytes written.
inline size_t to_wire(const CanFrame& f, std::span<uint8_t> out) noexcept {
  const size_t n = kCanWireHeader + f.len;
  if (out.size() < n || f.len > kCanFdMaxLen) return 0;
  out[0] = static_cast<uint8_t>(f.id);
  out[1] = static_cast<uint8_t>(f.id >> 8);
  out[2] = static_cast<uint8_t>(f.id >> 16);
  out[3] = static_cast<uint8_t>(f.id >> 24);
  out[4] = f.len;
  out[5] = f.flags;
  out[6] = 0;
  out[7] = 0;
  for (size_t i = 0; i < f.len; ++i) out[kCanWireHeader + i] = f.data[i];
  return n;
}

enum class WireError : uint8_t { kOk = 0, kTruncated, kLengthMismatch, kMalformed };

// Parses a kCanFrame input. kOk only for a well-formed frame (see valid()).
inline WireError from_wire(std::span<const uint8_t> in, CanFrame& f) noexcept {
  if (in.size() < kCanWireHeader) return WireError::kTruncated;
  f.id = static_cast<uint32_t>(in[0]) | static_cast<uint32_t>(in[1]) << 8 |
         static_cast<uint32_t>(in[2]) << 16 | static_cast<uint32_t>(in[3]) << 24;
  f.len = in[4];
  f.flags = in[5];
  f.reserved0 = 0;
  f.reserved1 = 0;
  if (in[6] != 0 || in[7] != 0 || f.len > kCanFdMaxLen) return WireError::kMalformed;
  if (in.size() != kCanWireHeader + f.len) return WireError::kLengthMismatch;
  for (size_t i = 0; i < f.len; ++i) f.data[i] = in[kCanWireHeader + i];
  for (size_t i = f.len; i < kCanFdMaxLen; ++i) f.data[i] = 0;
  return valid(f) ? WireError::kOk : WireError::kMalformed;
}

}  // namespace keel::hal
