#include "app/vehicle_setup.hpp"

namespace keel::app {

std::optional<config::VehicleFile> load_vehicle_file(const std::string& path, config::FileBundle& files,
                                                     config::Diagnostics& diag, bool* embedded) {
  auto text = files.get(path);
  const std::string why = text ? std::string() : files.last_error();
  if (embedded) *embedded = false;
  if (!text) {
    for (size_t i = 0; i < kEmbeddedVehicleCount; ++i) {
      if (path == kEmbeddedVehicles[i].path) {
        text = std::string(kEmbeddedVehicles[i].text);
        files.put(path, *text);
        if (embedded) *embedded = true;
        break;
      }
    }
  }
  if (!text) {
    std::string shipped;
    for (size_t i = 0; i < kEmbeddedVehicleCount; ++i) shipped += std::string(i ? ", " : "") + kEmbeddedVehicles[i].path;
    diag.error(path, 0, "", "cannot read vehicle file: " + why + " (shipped: " + shipped + ")");
    return std::nullopt;
  }
  return config::load_vehicle(*text, path, diag);
}

void read_vehicle_section(config::Table& root, config::FileBundle& files, config::Diagnostics& diag,
                          VehicleSetup& out) {
  if (auto v = root.table("vehicle", false)) {
    out.file = v->string("file", out.file);
    if (auto i = v->table("initial", false)) {
      auto& in = out.initial;
      in.north_m = i->number("north_m", -1e7, 1e7, in.north_m);
      in.east_m = i->number("east_m", -1e7, 1e7, in.east_m);
      in.depth_m = i->number("depth_m", -50.0, 11000.0, in.depth_m);
      in.roll_deg = i->number("roll_deg", -180.0, 180.0, in.roll_deg);
      in.pitch_deg = i->number("pitch_deg", -90.0, 90.0, in.pitch_deg);
      in.heading_deg = i->number("heading_deg", 0.0, 360.0, in.heading_deg);
      in.speed_mps = i->number("speed_mps", -20.0, 30.0, in.speed_mps);
      in.rpm = i->number("rpm", -1e4, 1e4, in.rpm);
      in.mbt_fwd_level = i->number("mbt_fwd_level", 0.0, 1.0, in.mbt_fwd_level);
      in.mbt_aft_level = i->number("mbt_aft_level", 0.0, 1.0, in.mbt_aft_level);
      i->finish();
    }
    v->finish();
  }
  if (!diag.ok()) return;
  auto vf = load_vehicle_file(out.file, files, diag, &out.embedded);
  if (vf) {
    out.vehicle = std::move(*vf);
    out.loaded = true;
  }
}

}  // namespace keel::app
