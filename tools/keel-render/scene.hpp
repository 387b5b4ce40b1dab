// What keel-render draws: the own ship, contacts and the periscope's orders at one instant,
// and the renderer that turns them into a frame (sea, sky, undersea, views, overlays).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/waves.hpp"

namespace keel::render {

enum class View { kPeriscope, kChase, kPlan };
enum class ContactType { kSubmarine, kShip, kTorpedo, kMissile };

struct Pose {
  double north_m = 0, east_m = 0, depth_m = 0;
  double roll_rad = 0, pitch_rad = 0, heading_rad = 0;
};

// An own weapon (from the weapons readout over DDS or a keel batch --tracks CSV).
enum class OwnWeapon : uint8_t { kNone = 0, kTorpedo = 1, kHarpoon = 2, kTomahawk = 3 };

struct Contact {
  ContactType type = ContactType::kShip;
  Pose pose;
  std::vector<std::array<double, 2>> track;  // north, east (oldest first)
  OwnWeapon weapon = OwnWeapon::kNone;       // an own weapon in flight (or its track when ended)
  bool ended = false;  // no longer running (detonated, sunk, gone): the track ends in a cross
};

struct FrameInput {
  double t_s = 0;  // simulated time
  Pose own;
  std::vector<std::array<double, 2>> own_track;
  std::vector<Contact> contacts;
  bool scope_raised = true;
  double scope_az_deg = 0;  // relative to the bow
  double scope_el_deg = 0;
  double zoom = 1.5;        // periscope power: 1.5 (low) or 6 (high)
};

// A bottom heightmap: values 0..1 (a grey PNG), one per cell_m square, centred on the NED
// origin, north up (row 0 the northern edge). Value v raises the bottom v * relief_m above
// RenderOptions::bottom_depth_m; outside the map the bottom is flat at that depth.
struct BottomMap {
  int width = 0, height = 0;
  std::vector<float> v;  // row-major, top row first
  double cell_m = 10.0;
  double relief_m = 50.0;
  [[nodiscard]] bool empty() const { return v.empty(); }
  // Bilinear between the cells' centres (clamped at the edges); 0 outside the map.
  [[nodiscard]] double value(double north_m, double east_m) const;
};

struct RenderOptions {
  View view = View::kPeriscope;
  double bottom_depth_m = 200.0;    // flat ocean bottom (or the heightmap's base)
  BottomMap bottom_map;             // empty: flat
  double mast_height_m = 17.0;      // raised periscope head above the hull axis
  double mast_lowered_m = 9.0;      // lowered: the top of the sail
  double mast_x_m = 8.0;            // forward of the body origin
  double hull_length_m = 110.0;     // own-ship mesh
  double hull_diameter_m = 10.0;
  double plan_range_m = 2000.0;     // plan view: half the height of the picture
  int carpet_rings = 64;            // polar wave carpet: rings x segments
  int carpet_segments = 128;
  double carpet_radius_m = 1500.0;
  double carpet_taper = 0.6;        // waves fade to flat from this fraction of the radius out
  // A smaller carpet under every surfaced contact beyond the own carpet (so far ships sit in
  // waves, not on the flat far ocean), and the contact heaves with the sea under it.
  bool contact_carpets = true;
  int contact_carpet_rings = 24;
  int contact_carpet_segments = 48;
  double contact_carpet_radius_m = 200.0;
  double contact_carpet_max_range_m = 20000.0;
};

struct FrameStats {
  size_t triangles = 0;
  double eye_up_m = 0;        // eye height above the mean sea level (periscope, chase)
  double eye_above_wave_m = 0;  // above the local wave surface (< 0: washed under)
  double fov_v_deg = 0;
  double horizon_dip_deg = 0;  // geometric dip of the horizon below the eye's level
  double view_heading_deg = 0, view_pitch_deg = 0;
  size_t contact_carpets = 0;  // carpets drawn under surfaced contacts this frame
  double bottom_depth_m = 0;   // the bottom under the own ship
};

// The bottom's depth at a point: flat, or raised by the heightmap.
double bottom_depth_at(const RenderOptions& opt, double north_m, double east_m);

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  // Compiles the shaders and builds the meshes (needs a current GL 3.3 core context).
  bool init(const RenderOptions& opt, const dynamics::WaveField& waves, std::string& error);
  FrameStats draw(const FrameInput& in, int width, int height);

  struct Impl;

 private:
  Impl* impl_ = nullptr;
};

}  // namespace keel::render
