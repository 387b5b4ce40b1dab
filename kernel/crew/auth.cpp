#include "kernel/crew/auth.hpp"

#include "kernel/le_bytes.hpp"

namespace keel::kernel::crew {

std::array<uint8_t, kMacHeaderBytes> mac_header_bytes(const MacHeader& h, size_t payload_len) noexcept {
  std::array<uint8_t, kMacHeaderBytes> b{};
  b[0] = 'K';
  b[1] = 'C';
  b[2] = kMacInputVersion;
  b[3] = h.station;
  b[4] = h.role;
  le::put_u32(b.data() + 5, h.data_id);
  le::put_u64(b.data() + 9, h.counter);
  const auto len = static_cast<uint16_t>(payload_len > 0xFFFF ? 0xFFFF : payload_len);
  b[17] = static_cast<uint8_t>(len);
  b[18] = static_cast<uint8_t>(len >> 8);
  b[19] = 0;  // reserved
  return b;
}

bool Authenticator::configure(std::span<const StationKey> keys, bool bench_mode, std::string& error) {
  index_.fill(kNone);
  bench_last_.fill(0);
  count_ = 0;
  bench_mode_ = bench_mode;
  for (const auto& k : keys) {
    if (k.id == kScenarioStation || k.id >= kAutohelmHolder) {
      error = "station " + std::to_string(k.id) + " (" + k.name +
              "): ids 0, 254 and 255 are reserved; stations are 1..253";
      return false;
    }
    if (index_[k.id] != kNone) {
      error = "station " + std::to_string(k.id) + " (" + k.name + "): listed twice";
      return false;
    }
    if (count_ >= kMaxStations) {
      error = "more than " + std::to_string(kMaxStations) + " stations";
      return false;
    }
    Slot& s = slots_[count_];
    s.id = k.id;
    s.last = 0;
    std::string e;
    if (!s.mac.configure(k.key, e)) {
      error = "station " + std::to_string(k.id) + ": " + e;
      return false;
    }
    names_[count_] = k.name;
    index_[k.id] = static_cast<uint8_t>(count_);
    ++count_;
  }
  return true;
}

std::string_view Authenticator::name_of(StationId s) const noexcept {
  if (s == kScenarioStation) return "scenario";
  if (index_[s] == kNone) return "";
  return names_[index_[s]];
}

uint64_t Authenticator::last_counter(StationId s) const noexcept {
  if (index_[s] != kNone) return slots_[index_[s]].last;
  return bench_last_[s];
}

uint64_t* Authenticator::last_ptr(StationId s) noexcept {
  if (index_[s] != kNone) return &slots_[index_[s]].last;
  if (bench_mode_) return &bench_last_[s];
  return nullptr;
}

AuthResult Authenticator::verify_full(const MacHeader& h, std::span<const uint8_t> payload,
                                      std::span<const uint8_t> mac) noexcept {
  uint64_t* last = last_ptr(h.station);
  if (last == nullptr) return AuthResult::kUnknownStation;
  if (!bench_mode_) {
    if (mac.size() < kMacBytes) return AuthResult::kBadLayout;
    MacTag t{};
    const auto hdr = mac_header_bytes(h, payload.size());
    if (!slots_[index_[h.station]].mac.compute(hdr, payload, t)) return AuthResult::kBadMac;
    if (!equal_truncated(t, mac, kMaxMacBits)) return AuthResult::kBadMac;
  }
  if (h.counter <= *last) return AuthResult::kReplay;
  *last = h.counter;
  return AuthResult::kOk;
}

ClassicVerdict Authenticator::verify_classic(StationId station, uint8_t role, uint32_t data_id,
                                             uint64_t fresh, const ClassicLayout& layout,
                                             std::span<const uint8_t> payload,
                                             std::span<const uint8_t> mac) noexcept {
  ClassicVerdict v;
  if (!valid(layout) || mac.size() < mac_bytes(layout)) {
    v.result = AuthResult::kBadLayout;
    return v;
  }
  uint64_t* last = last_ptr(station);
  if (last == nullptr) {
    v.result = AuthResult::kUnknownStation;
    return v;
  }
  const uint64_t c = reconstruct_counter(*last, fresh, layout.fresh_bits);
  v.counter = c;
  MacHeader h{station, role, data_id, c};
  if (bench_mode_) {
    if (c - *last > layout.window) {
      v.result = AuthResult::kOutOfWindow;
      return v;
    }
    *last = c;
    v.result = AuthResult::kOk;
    return v;
  }
  Cmac& cm = slots_[index_[station]].mac;
  MacTag t{};
  const auto hdr = mac_header_bytes(h, payload.size());
  const bool ok = cm.compute(hdr, payload, t) && equal_truncated(t, mac, layout.mac_bits);
  if (ok && c - *last <= layout.window) {
    *last = c;
    v.result = AuthResult::kOk;
    return v;
  }
  if (ok) {  // authentic, but further ahead than the window allows: needs a resync
    v.result = AuthResult::kOutOfWindow;
    return v;
  }
  // Classify the failure: the same low bits in the last accepted counter's epoch (<= last)
  // that authenticate mean an old frame sent again.
  const uint64_t m = uint64_t{1} << layout.fresh_bits;
  if (c >= m) {
    h.counter = c - m;
    const auto hdr2 = mac_header_bytes(h, payload.size());
    if (cm.compute(hdr2, payload, t) && equal_truncated(t, mac, layout.mac_bits)) {
      v.counter = h.counter;
      v.result = AuthResult::kReplay;
      return v;
    }
  }
  v.result = AuthResult::kBadMac;
  return v;
}

void Authenticator::hash_state(StateHasher& h) const noexcept {
  for (size_t i = 0; i < count_; ++i) {
    h.u64(slots_[i].id);
    h.u64(slots_[i].last);
  }
  if (bench_mode_) {
    for (uint64_t v : bench_last_) h.u64(v);
  }
}

bool Signer::configure(StationId station, const Key& key, std::string& error) {
  station_ = station;
  counter_ = 0;
  return mac_.configure(key, error);
}

bool Signer::mac_full(uint8_t role, uint32_t data_id, uint64_t counter,
                      std::span<const uint8_t> payload, MacTag& out) noexcept {
  const auto hdr = mac_header_bytes(MacHeader{station_, role, data_id, counter}, payload.size());
  return mac_.compute(hdr, payload, out);
}

bool Signer::mac_classic(uint8_t role, uint32_t data_id, uint64_t counter, const ClassicLayout& layout,
                         std::span<const uint8_t> payload, uint64_t& fresh_out,
                         std::span<uint8_t> mac_out) noexcept {
  if (!valid(layout) || mac_out.size() < mac_bytes(layout)) return false;
  MacTag t{};
  if (!mac_full(role, data_id, counter, payload, t)) return false;
  fresh_out = counter & ((uint64_t{1} << layout.fresh_bits) - 1);
  const size_t n = mac_bytes(layout);
  for (size_t i = 0; i < n; ++i) mac_out[i] = t[i];
  if (const unsigned rest = layout.mac_bits % 8; rest != 0) {
    mac_out[n - 1] = static_cast<uint8_t>(mac_out[n - 1] & (0xFFu << (8 - rest)));
  }
  return true;
}

std::string key_hex(const Key& key) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (uint8_t b : key) {
    s += kDigits[b >> 4];
    s += kDigits[b & 0xF];
  }
  return s;
}

bool parse_key(std::string_view hex, Key& out) noexcept {
  if (hex.size() != 2 * kKeyBytes) return false;
  auto nib = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (size_t i = 0; i < kKeyBytes; ++i) {
    const int hi = nib(hex[2 * i]);
    const int lo = nib(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i] = static_cast<uint8_t>((hi << 4) | lo);
  }
  return true;
}

}  // namespace keel::kernel::crew
