// candump's log format (can-utils `candump -l`, read by `canplayer` and `log2asc`):
//   (1700000000.020000) vcan0 100#6400FF00
//   (1700000000.020100) vcan0 12345678#R            extended id, remote request
//   (1700000000.020200) vcan0 123##1DEADBEEF         CAN FD, flags nibble 1 (BRS), data
//   (1700000000.020300) vcan0 20000040#0000000000000000   error frame (CAN_ERR_FLAG set)
//   (1700000000.020400) can0 20000040#0000000000000000 bridged
//                                    an error frame a remote bridge (a cannelloni peer)
//                                    reported: kCanBridged, advisory (Keel's marker; other
//                                    readers such as canplayer ignore a trailing word)
// Identifiers: 3 hex digits for 11-bit, 8 for 29-bit (SocketCAN flag bits included, so an
// error frame is 8 digits with 0x20000000 set). Data bytes are hex pairs, '.' separators
// allowed on input.
//
// format_candump_line() writes into a caller's buffer (no allocation; the I/O thread logs
// with it). parse_candump_line() is for start-up (--can-replay) and tools.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can/can_frame.hpp"

namespace keel::hal {

inline constexpr size_t kCandumpLineMax = 32 + 16 + 12 + 2 * kCanFdMaxLen + 4;
// The latest timestamp a log line may carry: its nanoseconds fit an int64 (year 2262).
inline constexpr int64_t kMaxCandumpSeconds = (INT64_MAX - 999'999'999) / 1'000'000'000;

// "(sec.usec) iface frame\n" into `out`; returns the length (0 when `out` is too small).
size_t format_candump_line(int64_t t_ns, std::string_view iface, const CanFrame& f,
                           std::span<char> out) noexcept;
// Just the frame part, as cansend takes it ("100#6400FF00"; cansend has no bridged
// marker, so kCanBridged is not written). Returns the length.
size_t format_cansend(const CanFrame& f, std::span<char> out) noexcept;

// Parses a frame in cansend syntax. false and `error` (what is wrong) otherwise.
bool parse_cansend(std::string_view text, CanFrame& f, std::string& error);

struct CandumpRecord {
  int64_t t_ns = 0;
  std::string iface;
  CanFrame frame;
};
// One log line; nullopt and `error` when malformed.
std::optional<CandumpRecord> parse_candump_line(std::string_view line, std::string& error);

// A whole log file. Errors name "file:line: what". Empty lines and '#' comments skipped.
bool read_candump_file(const std::string& path, std::vector<CandumpRecord>& out, std::string& error);

}  // namespace keel::hal
