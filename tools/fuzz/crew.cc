// libFuzzer target: the crew configuration reader (config/crew_config.cpp,
// read_crew_table: crew.toml through config::Table), one crew.toml per input. The key
// file it may name is not read (read_crew_table takes the table alone).
// Invariants: every diagnostic names the file; the values read are finite and in the
// ranges the arbiter relies on when the file has no problem; no sanitizer report.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "config/crew_config.hpp"
#include "tools/fuzz/loader_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel;
  config::Diagnostics diag;
  auto doc = config::Document::parse_text(fuzz::text_of(data, size), fuzz::kFuzzFile, diag);
  if (doc) {
    config::Table root = doc->root();
    kernel::crew::CrewConfig c;
    config::read_crew_table(root, c);
    if (diag.ok()) {
      if (!(std::isfinite(c.heartbeat_timeout_s) && c.heartbeat_timeout_s > 0 && std::isfinite(c.relief_timeout_s) &&
            c.relief_timeout_s >= 0 && std::isfinite(c.alarm_hold_s) && c.alarm_hold_s >= 0 &&
            std::isfinite(c.scenario_heartbeat_period_s) && c.scenario_heartbeat_period_s > 0)) {
        __builtin_trap();
      }
      for (double kn : c.eot_speeds_kn) {
        if (!std::isfinite(kn)) __builtin_trap();
      }
    }
  }
  fuzz::check_diagnostics(diag);
  return 0;
}
