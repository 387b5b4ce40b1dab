#include "hal/can/can_port.hpp"

#include <ctime>

#include "hal/can/cannelloni_port.hpp"
#include "hal/can/inproc_port.hpp"
#include "hal/can/socketcan_port.hpp"

namespace keel::hal {

const char* bus_state_name(BusState s) noexcept {
  switch (s) {
    case BusState::kActive: return "active";
    case BusState::kWarning: return "warning";
    case BusState::kPassive: return "passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "?";
}

BusState next_bus_state(BusState before, const CanFrame& f) noexcept {
  if ((f.id & kCanErrBusOff) != 0) return BusState::kBusOff;
  if ((f.id & kCanErrRestarted) != 0) return BusState::kActive;
  if ((f.id & kCanErrController) != 0 && before != BusState::kBusOff) {
    const uint8_t c = f.data[1];
    if ((c & (kCanCtrlRxPassive | kCanCtrlTxPassive)) != 0) return BusState::kPassive;
    if ((c & (kCanCtrlRxWarning | kCanCtrlTxWarning)) != 0) return BusState::kWarning;
    if ((c & kCanCtrlActive) != 0) return BusState::kActive;
  }
  return before;
}

void CanPort::note_error_frame(const CanFrame& f) noexcept {
  counters_.rx_error_frames.fetch_add(1, std::memory_order_relaxed);
  const BusState before = state_.load(std::memory_order_relaxed);
  const BusState s = next_bus_state(before, f);
  if (s == before) return;
  if (s == BusState::kBusOff) counters_.bus_off.fetch_add(1, std::memory_order_relaxed);
  if (before == BusState::kBusOff) counters_.restarts.fetch_add(1, std::memory_order_relaxed);
  state_.store(s, std::memory_order_relaxed);
}

void CanPort::note_remote_error_frame(const CanFrame& f) noexcept {
  counters_.rx_remote_error_frames.fetch_add(1, std::memory_order_relaxed);
  const BusState before = remote_state_.load(std::memory_order_relaxed);
  const BusState s = next_bus_state(before, f);
  if (s == BusState::kBusOff && before != BusState::kBusOff) {
    counters_.remote_bus_off.fetch_add(1, std::memory_order_relaxed);
  }
  remote_state_.store(s, std::memory_order_relaxed);
}

void CanPort::note_traffic() noexcept {
  if (remote_state_.load(std::memory_order_relaxed) == BusState::kBusOff) {
    remote_state_.store(BusState::kActive, std::memory_order_relaxed);
  }
  if (state_.load(std::memory_order_relaxed) == BusState::kBusOff) {
    counters_.restarts.fetch_add(1, std::memory_order_relaxed);
    state_.store(BusState::kActive, std::memory_order_relaxed);
  }
}

bool accept(std::span<const CanFilter> filters, const CanFrame& f) noexcept {
  if (filters.empty() || f.error()) return true;
  for (const CanFilter& flt : filters) {
    if (flt.extended == f.extended() && (f.id & flt.mask) == (flt.id & flt.mask)) return true;
  }
  return false;
}

int64_t can_wall_time_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

namespace {

bool parse_port(const std::string& s, uint16_t& out) {
  if (s.empty() || s.size() > 5) return false;
  uint32_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<uint32_t>(c - '0');
  }
  if (v == 0 || v > 65535) return false;
  out = static_cast<uint16_t>(v);
  return true;
}

}  // namespace

bool parse_can_spec(const std::string& spec, CanSpec& out, std::string& error) {
  const std::string allowed =
      "allowed: socketcan:IFACE (e.g. socketcan:vcan0), cannelloni:HOST:PORT[:LOCALPORT], inproc";
  out = CanSpec{};
  if (spec == "inproc" || spec.rfind("inproc:", 0) == 0) {
    out.kind = CanSpec::Kind::kInproc;
    out.iface = spec == "inproc" ? "inproc" : spec.substr(7);
    if (out.iface.empty()) out.iface = "inproc";
    return true;
  }
  if (spec.rfind("socketcan:", 0) == 0) {
    out.kind = CanSpec::Kind::kSocketCan;
    out.iface = spec.substr(10);
    if (out.iface.empty() || out.iface.size() >= 16) {
      error = "CAN spec '" + spec + "': interface name must be 1..15 characters; " + allowed;
      return false;
    }
    return true;
  }
  if (spec.rfind("cannelloni:", 0) == 0) {
    out.kind = CanSpec::Kind::kCannelloni;
    std::string rest = spec.substr(11);
    std::vector<std::string> parts;
    if (!rest.empty() && rest.front() == '[') {  // [::1]:PORT[:LOCALPORT]
      const size_t close = rest.find(']');
      if (close == std::string::npos) {
        error = "CAN spec '" + spec + "': unterminated '[' in the IPv6 address; " + allowed;
        return false;
      }
      parts.push_back(rest.substr(1, close - 1));
      rest = close + 1 < rest.size() ? rest.substr(close + 2) : "";
    } else {
      const size_t c = rest.find(':');
      parts.push_back(rest.substr(0, c));
      rest = c == std::string::npos ? "" : rest.substr(c + 1);
    }
    if (!rest.empty()) {
      const size_t c = rest.find(':');
      parts.push_back(rest.substr(0, c));
      if (c != std::string::npos) parts.push_back(rest.substr(c + 1));
    }
    if (parts.size() < 2 || parts.size() > 3 || parts[0].empty()) {
      error = "CAN spec '" + spec + "': expected cannelloni:HOST:PORT[:LOCALPORT]; " + allowed;
      return false;
    }
    out.host = parts[0];
    if (!parse_port(parts[1], out.port)) {
      error = "CAN spec '" + spec + "': port '" + parts[1] + "' must be 1..65535";
      return false;
    }
    out.local_port = out.port;
    if (parts.size() == 3 && !parse_port(parts[2], out.local_port)) {
      error = "CAN spec '" + spec + "': local port '" + parts[2] + "' must be 1..65535";
      return false;
    }
    return true;
  }
  error = "CAN spec '" + spec + "' is not known; " + allowed;
  return false;
}

std::unique_ptr<CanPort> make_can_port(const CanSpec& spec) {
  switch (spec.kind) {
    case CanSpec::Kind::kSocketCan: return std::make_unique<SocketCanPort>(spec.iface);
    case CanSpec::Kind::kCannelloni:
      return std::make_unique<CannelloniPort>(spec.host, spec.port, spec.local_port);
    case CanSpec::Kind::kInproc: return std::make_unique<InprocPort>(InprocBus::named(spec.iface));
  }
  return nullptr;
}

}  // namespace keel::hal
