// libFuzzer target: the run configuration reader (app/run_config.cpp, read_run_config:
// config/keel.toml's [kernel], [realtime], [world], [sea], [dis], [crew], [dds], [vehicle],
// [sensors], [weapons] and [can] sections, read by keel run, batch and check-config), one
// keel.toml per input. The files it names come from a replay-mode FileBundle that holds
// none of them, so only the shipped files compiled into Keel are found (no disk access:
// every run is deterministic); any other file named is a problem under that name.
// Invariants: every diagnostic is one line and names a place ("NAME:..."); when the file
// has no problem the kernel rate and the DIS/DDS/CAN figures are in the ranges the loops
// rely on; no sanitizer report (float-cast-overflow included).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/run_config.hpp"
#include "tools/fuzz/loader_check.hpp"

namespace {

void trap_unless(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel;
  config::Diagnostics diag;
  config::FileBundle files;
  files.set_replay(true);
  const app::RunConfig rc =
      app::read_run_config(fuzz::text_of(data, size), fuzz::kFuzzFile, files, diag);
  for (const std::string& line : diag.lines()) {
    trap_unless(line.find_first_of("\n\r") == std::string::npos);
    const size_t colon = line.find(':');
    trap_unless(colon != std::string::npos && colon > 0);
  }
  if (diag.ok()) {
    trap_unless(std::isfinite(rc.kernel.rate_hz) && rc.kernel.rate_hz >= 10.0 &&
                rc.kernel.rate_hz <= 1000.0);
    trap_unless(rc.realtime.fifo_priority >= 0 && rc.realtime.fifo_priority <= 99);
    trap_unless(std::isfinite(rc.dds.master_state_hz) && rc.dds.master_state_hz >= 0);
    trap_unless(std::isfinite(rc.dds.health_hz) && rc.dds.health_hz >= 0);
    trap_unless(rc.can.bus_cfg.restart_ms >= 1);
  }
  return 0;
}
