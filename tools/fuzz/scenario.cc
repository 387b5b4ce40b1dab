// libFuzzer target: the scenario loader (config/scenario.cpp, config/scenario_expect.cpp,
// the scenario crew sections; through config::Table), one scenario file per input.
// Invariants: every diagnostic names the file; an accepted scenario reports no problem,
// its orders are sorted by time and each one's kOrder payload decodes as crew decodes it;
// no sanitizer report.
#include <cstddef>
#include <cstdint>

#include "config/scenario.hpp"
#include "kernel/crew/wire.hpp"
#include "tools/fuzz/loader_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel;
  config::Diagnostics diag;
  const auto s = config::load_scenario(fuzz::text_of(data, size), fuzz::kFuzzFile, diag);
  fuzz::check_diagnostics(diag);
  if (!s) return 0;
  if (!diag.ok()) __builtin_trap();
  for (size_t i = 0; i < s->orders.size(); ++i) {
    if (i > 0 && s->orders[i].t_s < s->orders[i - 1].t_s) __builtin_trap();
    const std::vector<uint8_t> p = config::encode_scenario_order(s->orders[i]);
    kernel::crew::CrewMessage m;
    if (kernel::crew::decode_order(p, m) != kernel::crew::DecodeResult::kOk) __builtin_trap();
  }
  return 0;
}
