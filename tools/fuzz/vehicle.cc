// libFuzzer target: the vehicle loader (config/vehicle_loader.cpp, through config::Table),
// one vehicle file per input; a file it accepts is then flown: the dynamics model is built
// from it and advanced a few ticks with the rudder over, planes down and the screw turning.
// Invariants: every diagnostic names the file; an accepted file reports no problem; the
// model stays finite (advance() reports a non-finite step and restores the state); no
// sanitizer report (float-cast-overflow included).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "config/vehicle_loader.hpp"
#include "dynamics/model.hpp"
#include "tools/fuzz/loader_check.hpp"

namespace {

bool finite(const keel::dynamics::State& s) {
  return s.pos_ned_m.allFinite() && s.nu.allFinite() && std::isfinite(s.q_ned_body.w()) &&
         std::isfinite(s.q_ned_body.x()) && std::isfinite(s.q_ned_body.y()) && std::isfinite(s.q_ned_body.z()) &&
         std::isfinite(s.rpm) && std::isfinite(s.rudder_rad) && std::isfinite(s.stern_planes_rad);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel;
  config::Diagnostics diag;
  const auto v = config::load_vehicle(fuzz::text_of(data, size), fuzz::kFuzzFile, diag);
  fuzz::check_diagnostics(diag);
  if (!v) return 0;
  if (!diag.ok()) __builtin_trap();
  dynamics::Model m(v->params);
  dynamics::State s;
  s.pos_ned_m.z() = 30;
  s.nu(0) = 5;
  dynamics::Orders o;
  o.rudder_rad = 0.35;
  o.stern_planes_rad = -0.2;
  o.rpm = 150;
  for (int i = 0; i < 10; ++i) {
    m.actuate(s, o, 0.1);
    (void)m.update_tanks(s, o, 0.1);
    (void)m.advance(s, 0.1);
    if (!finite(s)) __builtin_trap();
  }
  return 0;
}
