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

// A keel batch --tracks CSV (app/tracks_writer.hpp: t_s, id, kind, marking, north_m,
// east_m, depth_m, heading_deg, speed_mps, destroyed; one row per entity per output
// interval): own weapons (torpedo, harpoon, tomahawk) and contacts with their tracks.
class TrackSet {
 public:
  // Errors name the file, line and column.
  static std::optional<TrackSet> read(const std::string& path, std::string& error);
  // Every entity that has started by t_s: where it is (interpolated), its track up to
  // there, and ended when its rows stopped more than two intervals before t_s (or it was
  // destroyed): then it stays where its last row put it.
  [[nodiscard]] std::vector<Contact> at(double t_s) const;
  [[nodiscard]] size_t size() const { return entities_.size(); }

 private:
  struct Entity {
    std::string id, kind;
    std::vector<TimedPose> rows;
    double destroyed_t = -1;
  };
  std::vector<Entity> entities_;
  double interval_s_ = 1.0;
};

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
