#include "app/can_config.hpp"

#include <charconv>

namespace keel::app {
namespace {

bool parse_hex(std::string_view s, uint32_t& out) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out, 16);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

void read_can_config(config::Table& t, CanConfig& out) {
  out.bus = t.string("bus", out.bus);
  if (!out.bus.empty()) {
    std::string err;
    if (!hal::parse_can_spec(out.bus, out.spec, err)) t.error("bus", err);
  }
  auto& p = out.bus_cfg.port;
  p.fd = t.boolean("fd", p.fd);
  p.error_frames = t.boolean("error_frames", p.error_frames);
  p.timestamps = t.boolean("timestamps", p.timestamps);
  if (t.has("filters")) {
    p.filters.clear();
    for (const std::string& f : t.strings("filters")) {
      const size_t slash = f.find('/');
      hal::CanFilter flt;
      if (slash == std::string::npos || !parse_hex(std::string_view(f).substr(0, slash), flt.id) ||
          !parse_hex(std::string_view(f).substr(slash + 1), flt.mask) || flt.id > hal::kCanEffMask ||
          flt.mask > hal::kCanEffMask) {
        t.error("filters", "'" + f + "' is not ID/MASK in hex (e.g. \"100/700\"), allowed up to 1FFFFFFF");
        continue;
      }
      flt.extended = flt.id > hal::kCanSffMask || flt.mask > hal::kCanSffMask;
      p.filters.push_back(flt);
    }
  }
  const size_t pol = t.choice("tx_full_policy", {"replace_same_id", "drop_oldest", "drop_newest"},
                              static_cast<size_t>(out.bus_cfg.tx_policy));
  out.bus_cfg.tx_policy = static_cast<hal::TxFullPolicy>(pol);
  out.bus_cfg.restart_ms = static_cast<uint32_t>(t.integer("restart_ms", 1, 60000, out.bus_cfg.restart_ms));
  out.bus_cfg.max_frames_per_tick = static_cast<uint32_t>(
      t.integer("max_frames_per_tick", 1, 4096, out.bus_cfg.max_frames_per_tick));
  out.consoles.master_period_ms =
      static_cast<uint32_t>(t.integer("master_period_ms", 10, 10000, out.consoles.master_period_ms));
  out.consoles.min_gap_ms = static_cast<uint32_t>(t.integer("master_min_gap_ms", 0, 10000, out.consoles.min_gap_ms));
  out.consoles.freshness_window =
      static_cast<uint32_t>(t.integer("freshness_window", 1, 255, out.consoles.freshness_window));
  out.bus_cfg.log_path = t.string("log", out.bus_cfg.log_path);
  out.replay = t.string("replay", out.replay);
  t.finish();
}

}  // namespace keel::app
