// Authentication of crew inputs: AES-128-CMAC per station plus a freshness counter
// (AUTOSAR SecOC's scheme), for CAN classic, CAN FD and network inputs alike.
//
// What is authenticated (the "MAC input"), for every transport:
//     "KC" u8 version=1, u8 station, u8 role, u32 data_id LE, u64 counter LE,
//     u16 payload_len LE, payload bytes
//   station  the sending station's id (its key is looked up by it)
//   role     the role the input is labelled with (kNoRole when none)
//   data_id  what the payload is (SecOC Data ID): for CAN the 29-bit or 11-bit CAN id;
//            for crew wire messages kWireDataId | message type (kernel/crew/wire.hpp)
//   counter  the station's freshness counter, 64 bits, strictly increasing per station
//            over every authenticated message it sends (all data ids share it)
//   payload  the message's data bytes (the CAN signals; the crew wire body)
//
// Two verification forms (docs/decisions/040-crew-mac-and-freshness.md):
//  - verify_full: CAN FD and network inputs. The full 64-bit counter and >= 128 bits of
//    MAC travel with the message. Accepted when the MAC is right and counter > last.
//  - verify_classic: CAN classic (8 data bytes). Only the low `fresh_bits` of the counter
//    and the leading `mac_bits` (>= 24) of the MAC travel. Resynchronisation rule: with
//    L = the last accepted counter and M = 2^fresh_bits, the receiver reconstructs
//        C = (L with its low fresh_bits replaced by t); if C <= L then C += M
//    (the smallest counter > L whose low bits are t) and accepts only when
//    C - L <= window (window < M) and the truncated MAC computed with C matches. A
//    station that fell more than `window` behind is resynchronised by any verify_full
//    message or by a classic frame with a wide freshness field (fresh_bits up to 32).
//    A refused frame is classified: if the MAC matches the counter from L's own epoch
//    (a value <= L), it is a replay (crew.replay); otherwise crew.bad_mac.
//
// Freshness state (last accepted counter per station) lives here, is part of the state
// hash, and changes only on acceptance: a replay reproduces every decision.
// Bench mode (crew.toml bench_mode = true or --crew-bench-mode): MACs are not checked and
// unknown stations are admitted; counters are still checked. The master state shows it.
//
// Run phase: verify_* and the Signer's mac_* never allocate, block or throw.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kernel/crew/mac.hpp"
#include "kernel/state_hash.hpp"

namespace keel::kernel::crew {

using StationId = uint8_t;
inline constexpr StationId kScenarioStation = 0;  // the scenario/CLI station (trusted, internal)
inline constexpr StationId kAutohelmHolder = 0xFE;  // "holder" shown when the autohelm has the helm
inline constexpr StationId kNoStation = 0xFF;
inline constexpr size_t kMaxStations = 32;  // configured stations (consoles, panels)

inline constexpr uint8_t kMacInputVersion = 1;
inline constexpr size_t kMacHeaderBytes = 20;
inline constexpr unsigned kMinMacBits = 24;
inline constexpr unsigned kMaxMacBits = 8 * kMacBytes;
inline constexpr unsigned kMaxFreshBits = 32;

// Why a message was refused (or kOk). Each maps to one kernel::Rejections reason.
enum class AuthResult : uint8_t {
  kOk = 0,
  kUnknownStation,  // crew.unknown_station: no key for this station id
  kBadMac,          // crew.bad_mac: MAC does not match (forged, corrupted, wrong key)
  kReplay,          // crew.replay: authentic but not newer than the last accepted counter
  kOutOfWindow,     // crew.out_of_window: classic counter too far ahead (needs a resync)
  kBadLayout,       // crew.malformed: fresh_bits/mac_bits/window or lengths not allowed
};
inline constexpr size_t kAuthResultCount = 6;
// Rejection reason names, indexed by AuthResult (kOk has none).
inline constexpr std::array<std::string_view, kAuthResultCount> kAuthReasonNames{
    "", "crew.unknown_station", "crew.bad_mac", "crew.replay", "crew.out_of_window",
    "crew.malformed"};

struct MacHeader {
  StationId station = 0;
  uint8_t role = 0xFF;
  uint32_t data_id = 0;
  uint64_t counter = 0;
};

// The fixed 20-byte header of the MAC input (the payload follows it).
std::array<uint8_t, kMacHeaderBytes> mac_header_bytes(const MacHeader& h, size_t payload_len) noexcept;

// A CAN classic SecOC-style layout: how many counter and MAC bits travel, and how far
// ahead of the last accepted counter a reconstructed counter may be.
struct ClassicLayout {
  uint8_t fresh_bits = 8;   // 1..32
  uint8_t mac_bits = 24;    // 24..128
  uint32_t window = 64;     // 1 .. 2^fresh_bits - 1
};
[[nodiscard]] constexpr bool valid(const ClassicLayout& l) noexcept {
  if (l.fresh_bits < 1 || l.fresh_bits > kMaxFreshBits) return false;
  if (l.mac_bits < kMinMacBits || l.mac_bits > kMaxMacBits) return false;
  const uint64_t m = uint64_t{1} << l.fresh_bits;
  return l.window >= 1 && l.window < m;
}
// Bytes the truncated MAC occupies (ceil(mac_bits / 8)).
[[nodiscard]] constexpr size_t mac_bytes(const ClassicLayout& l) noexcept {
  return (static_cast<size_t>(l.mac_bits) + 7) / 8;
}
// The resynchronisation rule: the smallest counter > last whose low bits are `fresh`.
[[nodiscard]] constexpr uint64_t reconstruct_counter(uint64_t last, uint64_t fresh,
                                                     unsigned fresh_bits) noexcept {
  const uint64_t m = uint64_t{1} << fresh_bits;
  const uint64_t t = fresh & (m - 1);
  uint64_t c = (last & ~(m - 1)) | t;
  if (c <= last) c += m;
  return c;
}

struct StationKey {
  StationId id = 0;
  std::string name;  // for messages and the summary
  Key key{};
};

// Result of verify_classic: the outcome and the reconstructed full counter.
struct ClassicVerdict {
  AuthResult result = AuthResult::kBadLayout;
  uint64_t counter = 0;
};

class Authenticator {
 public:
  Authenticator() = default;
  Authenticator(const Authenticator&) = delete;
  Authenticator& operator=(const Authenticator&) = delete;

  // Configure phase: one keyed CMAC context per station. False and `error` on a duplicate
  // id, too many stations, station 0 given a key (it is internal), or an OpenSSL failure.
  [[nodiscard]] bool configure(std::span<const StationKey> keys, bool bench_mode, std::string& error);

  [[nodiscard]] bool bench_mode() const noexcept { return bench_mode_; }
  [[nodiscard]] bool known(StationId s) const noexcept { return index_[s] != kNone; }
  [[nodiscard]] size_t station_count() const noexcept { return count_; }
  [[nodiscard]] StationId station_at(size_t i) const noexcept { return slots_[i].id; }
  [[nodiscard]] std::string_view name_of(StationId s) const noexcept;
  [[nodiscard]] uint64_t last_counter(StationId s) const noexcept;

  // Run phase. On kOk the station's last accepted counter becomes h.counter.
  // `mac` must hold at least kMacBytes bytes (it is compared over all 128 bits).
  [[nodiscard]] AuthResult verify_full(const MacHeader& h, std::span<const uint8_t> payload,
                                       std::span<const uint8_t> mac) noexcept;
  // Run phase. `mac` holds mac_bytes(layout) bytes, most significant bit first.
  [[nodiscard]] ClassicVerdict verify_classic(StationId station, uint8_t role, uint32_t data_id,
                                              uint64_t fresh, const ClassicLayout& layout,
                                              std::span<const uint8_t> payload,
                                              std::span<const uint8_t> mac) noexcept;

  // Feeds every station's last accepted counter (the freshness state).
  void hash_state(StateHasher& h) const noexcept;

 private:
  static constexpr uint8_t kNone = 0xFF;
  struct Slot {
    StationId id = 0;
    uint64_t last = 0;
    Cmac mac;
  };
  [[nodiscard]] uint64_t* last_ptr(StationId s) noexcept;
  std::array<uint8_t, 256> index_{};
  std::array<Slot, kMaxStations> slots_{};
  std::array<uint64_t, 256> bench_last_{};  // bench mode: counters of keyless stations
  size_t count_ = 0;
  bool bench_mode_ = false;
  std::array<std::string, kMaxStations> names_{};
};

// The sending side, for consoles, panels, test tools and the scenario loader: one
// station's key and its counter. mac_* never allocate (usable on any thread).
class Signer {
 public:
  [[nodiscard]] bool configure(StationId station, const Key& key, std::string& error);
  [[nodiscard]] StationId station() const noexcept { return station_; }
  // The next counter to use (strictly increasing; starts at 1 unless set).
  uint64_t next_counter() noexcept { return ++counter_; }
  void set_counter(uint64_t last_used) noexcept { counter_ = last_used; }
  [[nodiscard]] uint64_t counter() const noexcept { return counter_; }

  // Full 128-bit tag over the MAC input with `counter`.
  [[nodiscard]] bool mac_full(uint8_t role, uint32_t data_id, uint64_t counter,
                              std::span<const uint8_t> payload, MacTag& out) noexcept;
  // CAN classic: `fresh_out` = low layout.fresh_bits of counter; `mac_out` (mac_bytes(layout)
  // bytes) = the leading layout.mac_bits of the tag, unused low bits of the last byte zero.
  [[nodiscard]] bool mac_classic(uint8_t role, uint32_t data_id, uint64_t counter,
                                 const ClassicLayout& layout, std::span<const uint8_t> payload,
                                 uint64_t& fresh_out, std::span<uint8_t> mac_out) noexcept;

 private:
  StationId station_ = 0;
  uint64_t counter_ = 0;
  Cmac mac_;
};

// The key file (read_key_file, write_key_file) is config/key_file.hpp: the kernel reads no files.
// Hex (lower case) of a key, and back. parse_key is false unless exactly 32 hex digits.
std::string key_hex(const Key& key);
[[nodiscard]] bool parse_key(std::string_view hex, Key& out) noexcept;

}  // namespace keel::kernel::crew
