// Where keel-render's frames come from: a `keel batch` CSV (--state run.csv) or a running
// Keel over DDS (net/dds/watch.hpp), interpolated on the samples' simulated time.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "net/dds/watch.hpp"
#include "tools/keel-render/scene.hpp"

namespace keel::render {

struct TimedPose {
  double t_s = 0;
  Pose pose;
};

// Linear interpolation between the samples bracketing t_s (headings the short way round);
// before the first or after the last sample, that sample. `samples` sorted by time.
Pose interpolate(const std::vector<TimedPose>& samples, double t_s);

// Reads a keel batch CSV (t_s, north_m, east_m, depth_m, roll_deg, pitch_deg, heading_deg
// columns, by name). Errors name the file, line and column.
std::optional<std::vector<TimedPose>> read_state_csv(const std::string& path, std::string& error);

// A contact given on the command line: TYPE,NORTH_M,EAST_M,DEPTH_M,HEADING_DEG[,SPEED_MPS]
// (TYPE submarine|ship|torpedo|missile), moving in a straight line from t = 0.
struct ScriptedContact {
  ContactType type = ContactType::kShip;
  Pose start;
  double speed_mps = 0;
  [[nodiscard]] Contact at(double t_s) const;
};
std::optional<ScriptedContact> parse_contact(const std::string& spec, std::string& error);

// DIS entity type -> what to draw: munitions are torpedoes (subsurface) or missiles,
// platforms submarines (subsurface) or ships.
ContactType contact_type(uint8_t kind, uint8_t domain);

}  // namespace keel::render
