// libFuzzer target: the sensors-file loader (config/sensors_loader.cpp, load_sensors_file:
// config/sensors/sonar.toml's [sonar] and [[contact_types]], read by keel run and
// `keel check-config`), one sensors file per input.
// Invariants: every diagnostic names the file and is one line; a file accepted reports no
// problem and gives finite figures the sonar model can divide by (positive intervals,
// range, beamwidth; non-negative sigmas and absorption), at most kMaxContactTypes types;
// no sanitizer report (float-cast-overflow included).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "config/sensors_loader.hpp"
#include "tools/fuzz/loader_check.hpp"

namespace {

void trap_unless(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel;
  config::Diagnostics diag;
  kernel::sensors::SensorsConfig out;
  const bool ok = config::load_sensors_file(fuzz::text_of(data, size), fuzz::kFuzzFile, diag, out);
  fuzz::check_diagnostics(diag);
  if (!ok) return 0;
  trap_unless(diag.ok());
  trap_unless(out.type_count <= out.types.size());
  const auto& s = out.sonar;
  if (s.present) {
    trap_unless(std::isfinite(s.absorption_db_per_m) && s.absorption_db_per_m >= 0);
    for (double a : s.ambient_db) trap_unless(std::isfinite(a));
    trap_unless(std::isfinite(s.directivity_index_db) && std::isfinite(s.detection_threshold_db));
    trap_unless(std::isfinite(s.bearing_sigma_rad) && s.bearing_sigma_rad >= 0);
    trap_unless(std::isfinite(s.bearing_sigma_min_rad) && s.bearing_sigma_min_rad >= 0);
    trap_unless(std::isfinite(s.bearing_interval_s) && s.bearing_interval_s > 0);
    trap_unless(std::isfinite(s.waterfall_interval_s) && s.waterfall_interval_s > 0);
    trap_unless(std::isfinite(s.max_range_m) && s.max_range_m > 0);
    trap_unless(std::isfinite(s.beamwidth_rad) && s.beamwidth_rad > 0);
  }
  for (size_t i = 0; i < out.type_count; ++i) {
    const auto& t = out.types[i];
    trap_unless(std::isfinite(t.masthead_height_m) && t.masthead_height_m >= 0);
    trap_unless(t.match_fields >= 1 && t.match_fields <= 6);
  }
  return 0;
}
