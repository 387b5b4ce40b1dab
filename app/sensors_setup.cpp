#include "app/sensors_setup.hpp"

#include <cstdint>

#include "config/sensors_loader.hpp"

namespace keel::app {

void read_sensors_section(config::Table& root, config::FileBundle& files, config::Diagnostics& diag,
                          SensorsSetup& out) {
  auto& env = out.config.environment;
  auto& tma = out.config.tma;
  if (auto s = root.table("sensors", false)) {
    out.enabled = s->boolean("enabled", out.enabled);
    out.file = s->string("file", out.file);
    env.visibility_m = s->number("visibility_km", 0.0, 500.0, env.visibility_m / 1000.0) * 1000.0;
    env.seed = static_cast<uint64_t>(s->integer("seed", 0, INT64_MAX, static_cast<int64_t>(env.seed)));
    tma.solve_interval_s = s->number("tma_solve_interval_s", 0.1, 600.0, tma.solve_interval_s);
    tma.min_observations = static_cast<size_t>(
        s->integer("tma_min_observations", 4, static_cast<int64_t>(kernel::sensors::kHistory),
                   static_cast<int64_t>(tma.min_observations)));
    tma.min_span_s = s->number("tma_min_span_s", 0.0, 86400.0, tma.min_span_s);
    s->finish();
  }
  if (!out.enabled) return;
  auto text = files.get(out.file);
  if (!text && out.file == kDefaultSensorsFile) {
    text = std::string(kEmbeddedSensorsFile);
    files.put(out.file, *text);
  }
  if (!text) {
    diag.error(out.file, 0, "",
               "cannot read sensors file: " + files.last_error() + " (shipped: config/sensors/sonar.toml)");
    return;
  }
  (void)config::load_sensors_file(*text, out.file, diag, out.config);
}

}  // namespace keel::app
