// libFuzzer target: the weapons data loaders (config/weapons_loader.cpp, through
// config::Table): the first byte picks the file kind (0 mission, 1 torpedo, 2 Harpoon,
// 3 Tomahawk), the rest is the file.
// Invariants: every diagnostic names the file; an accepted file reports no problem and an
// accepted mission's waypoints and target are finite north/east/altitude, at most
// kMaxWaypoints of them; no sanitizer report.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/weapons_loader.hpp"
#include "tools/fuzz/loader_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel;
  if (size < 1) return 0;
  const std::string text = fuzz::text_of(data + 1, size - 1);
  config::Diagnostics diag;
  bool ok = false;
  switch (data[0] % 4) {
    case 0: {
      static const dynamics::NedOrigin origin(0.6, -1.3);
      kernel::weapons::Mission m;
      ok = config::load_mission_file(text, fuzz::kFuzzFile, diag, origin, m);
      if (ok) {
        if (m.waypoint_count > m.waypoints.size()) __builtin_trap();
        for (size_t i = 0; i <= m.waypoint_count; ++i) {
          const kernel::weapons::Waypoint& w = i < m.waypoint_count ? m.waypoints[i] : m.target;
          if (!std::isfinite(w.north_m) || !std::isfinite(w.east_m) || !std::isfinite(w.alt_m)) __builtin_trap();
        }
      }
      break;
    }
    case 1: {
      kernel::weapons::TorpedoSpec t;
      ok = config::load_torpedo_file(text, fuzz::kFuzzFile, diag, t);
      break;
    }
    default: {
      kernel::weapons::MissileSpec s;
      ok = config::load_missile_file(text, fuzz::kFuzzFile, diag, s, data[0] % 4 == 2);
      break;
    }
  }
  fuzz::check_diagnostics(diag);
  if (ok && !diag.ok()) __builtin_trap();
  return 0;
}
