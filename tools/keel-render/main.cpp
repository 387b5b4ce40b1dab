// keel-render: Keel's renderer, its own process. Draws the sea (far ocean + wave carpet
// from the kernel's own wave model, dynamics/waves.hpp), the sky, the undersea world and
// the contacts, as a periscope, chase or plan view; in a window (SDL2) or headless (EGL,
// Mesa llvmpipe). Fed by a running Keel over DDS (VehicleState, RemoteEntity, MasterState;
// it never slows the kernel: a slow renderer misses samples) or by a keel batch CSV.
//
//   keel-render [--view periscope|chase|plan] [--state run.csv | DDS] [--screenshot out.png --at T...]
//               [--config keel.toml] [--sea-state N] [--sea-seed N] [--wind-from DEG]
//   keel-render --frames N     headless frame-time benchmark (JSON line)
//   keel-render --probe N,E,T  the wave height there, to the last bit (JSON line)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <sys/resource.h>

#include <CLI/CLI.hpp>

#include "app/cli.hpp"
#include <nlohmann/json.hpp>

#include "app/run_config.hpp"
#include "config/toml_reader.hpp"
#include "kernel/control_fields.hpp"
#include "net/dds/watch.hpp"
#include "tools/keel-render/context.hpp"
#include "tools/keel-render/gl.hpp"
#include "tools/keel-render/image.hpp"
#include "tools/keel-render/scene.hpp"
#include "tools/keel-render/source.hpp"

namespace {

using namespace keel::render;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Options {
  std::string view = "periscope";
  std::string screenshot;
  std::vector<double> at;
  std::string state_csv;
  std::string tracks_csv;
  std::string config;
  int sea_state = -1;
  int64_t sea_seed = -1;
  double wind_from = -1;
  int width = 1024, height = 768;
  int frames = 0;
  bool floor = false;  // --frames with --floor: clear-and-finish frames only (the bench floor)
  std::vector<std::string> contacts;
  std::vector<std::string> probes;
  double scope_az = 0, scope_el = 0, zoom = 1.5;
  bool scope_lowered = false;
  double bottom = 200.0;
  std::string bottom_map;
  double bottom_cell = 10.0, bottom_relief = 50.0;
  double plan_range = 2000.0;
  double carpet_radius = 1500.0;
  bool no_contact_carpets = false;
  double timeout_s = 60.0;
  uint32_t domain = 0;
};

double process_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

std::string indexed(const std::string& path, size_t i, size_t n) {
  if (n <= 1) return path;
  const auto dot = path.rfind('.');
  const std::string stem = dot == std::string::npos ? path : path.substr(0, dot);
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  return stem + "-" + std::to_string(i) + ext;
}

// Periscope orders from the master state (raised, azimuth, elevation).
void apply_master(const keel::net::dds::WatchMaster& m, FrameInput& in) {
  if (!m.valid) return;
  using keel::kernel::Field;
  in.scope_raised = m.controls[static_cast<size_t>(Field::kPeriscope)] >= 0.5;
  in.scope_az_deg = m.controls[static_cast<size_t>(Field::kPeriscopeAzimuthDeg)];
  in.scope_el_deg = m.controls[static_cast<size_t>(Field::kPeriscopeElevationDeg)];
  // periscope_zoom: low or high power, the Type 18's 1.5x and 6x (config/vehicles/ssn.toml
  // [periscope] magnification_low/_high; scene.cpp gives 32 and 8 deg fields for them).
  in.zoom = m.controls[static_cast<size_t>(Field::kPeriscopeZoom)] >= 0.5 ? 6.0 : 1.5;
}

// Remote entities with the tracks this renderer has seen them run (one point a second).
struct Tracks {
  std::map<std::tuple<uint16_t, uint16_t, uint16_t>, std::vector<std::array<double, 2>>> points;
  std::vector<Contact> update(const std::vector<keel::net::dds::WatchEntity>& ents) {
    std::vector<Contact> out;
    for (const auto& e : ents) {
      Contact c;
      c.type = contact_type(e.kind, e.domain);
      c.pose = {e.pos_ned_m[0], e.pos_ned_m[1], e.pos_ned_m[2], e.roll_rad, e.pitch_rad, e.heading_rad};
      auto& t = points[std::make_tuple(e.site, e.application, e.entity)];
      if (t.empty() || std::hypot(t.back()[0] - c.pose.north_m, t.back()[1] - c.pose.east_m) > 5.0) {
        t.push_back({c.pose.north_m, c.pose.east_m});
        if (t.size() > 2000) t.erase(t.begin());
      }
      c.track = t;
      out.push_back(std::move(c));
    }
    return out;
  }
};

// Own weapons from the master state's weapons readout (the watcher keeps their tracks):
// torpedoes and missiles, ended once they left the readout (detonated).
std::vector<Contact> own_weapons(const std::vector<keel::net::dds::WatchFlightTrack>& flights) {
  std::vector<Contact> out;
  for (const auto& f : flights) {
    Contact c;
    c.weapon = f.kind >= 1 && f.kind <= 3 ? static_cast<OwnWeapon>(f.kind) : OwnWeapon::kTorpedo;
    c.type = c.weapon == OwnWeapon::kTorpedo ? ContactType::kTorpedo : ContactType::kMissile;
    c.pose = {f.last.north_m, f.last.east_m, -f.last.up_m, 0, 0, f.last.heading_deg * kDeg};
    c.ended = !f.in_flight;
    c.track.reserve(f.points.size() + 1);
    for (const auto& p : f.points) c.track.push_back({p[0], p[1]});
    c.track.push_back({c.pose.north_m, c.pose.east_m});
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<TimedPose> to_timed(const std::vector<keel::net::dds::WatchVehicle>& h) {
  std::vector<TimedPose> out;
  out.reserve(h.size());
  for (const auto& v : h) {
    out.push_back({static_cast<double>(v.t_sample_ns) * 1e-9,
                   {v.pos_ned_m[0], v.pos_ned_m[1], v.pos_ned_m[2], v.roll_rad, v.pitch_rad, v.heading_rad}});
  }
  return out;
}

int run(const Options& o) {
  // The sea: the run configuration's [sea] (the embedded default unless --config), then
  // the command line.
  keel::dynamics::SeaConfig sea;
  {
    keel::config::Diagnostics diag;
    keel::config::FileBundle files;
    std::string text = keel::app::kEmbeddedConfig, name = "embedded default";
    if (!o.config.empty()) {
      auto t = keel::config::read_file(o.config);
      if (!t) {
        std::cerr << "keel-render: " << o.config << ": cannot read\n";
        return 3;
      }
      text = *t;
      name = o.config;
    }
    auto doc = keel::config::Document::parse_text(text, name, diag);
    if (doc) {
      keel::config::Table root = doc->root();
      if (auto s = root.table("sea", false)) keel::app::read_sea(*s, sea);
    }
    if (!diag.ok()) {
      std::cerr << diag.text() << '\n';
      return 3;
    }
  }
  if (o.sea_state >= 0) sea.state = o.sea_state;
  if (o.sea_seed >= 0) sea.seed = static_cast<uint64_t>(o.sea_seed);
  if (o.wind_from >= 0) sea.wind_from_deg = o.wind_from;
  const keel::dynamics::WaveField waves(sea);

  if (!o.probes.empty()) {
    nlohmann::json j;
    j["state"] = sea.state;
    j["seed"] = sea.seed;
    j["wind_from_deg"] = sea.wind_from_deg;
    for (const auto& p : o.probes) {
      double n = 0, e = 0, t = 0;
      char tail = 0;
      if (std::sscanf(p.c_str(), "%lf,%lf,%lf%c", &n, &e, &t, &tail) != 3) {
        std::cerr << "keel-render: --probe wants NORTH_M,EAST_M,T_S\n";
        return 2;
      }
      const double h = waves.height_m(n, e, t);
      char hex[64];
      std::snprintf(hex, sizeof hex, "%a", h);
      j["heights"].push_back({{"north_m", n}, {"east_m", e}, {"t_s", t}, {"height_m", h}, {"hex", hex}});
    }
    std::cout << j.dump() << std::endl;
    return 0;
  }

  RenderOptions ro;
  ro.view = o.view == "chase" ? View::kChase : o.view == "plan" ? View::kPlan : View::kPeriscope;
  ro.bottom_depth_m = o.bottom;
  if (!o.bottom_map.empty()) {
    std::string e;
    if (!read_png_grey(o.bottom_map, ro.bottom_map.width, ro.bottom_map.height, ro.bottom_map.v, e)) {
      std::cerr << "keel-render: --bottom-heightmap " << e << '\n';
      return 3;
    }
    ro.bottom_map.cell_m = o.bottom_cell;
    ro.bottom_map.relief_m = o.bottom_relief;
  }
  ro.plan_range_m = o.plan_range;
  ro.carpet_radius_m = o.carpet_radius;
  ro.contact_carpets = !o.no_contact_carpets;
  const bool headless = !o.screenshot.empty() || o.frames > 0;
  std::string err;
  std::unique_ptr<Context> ctx =
      headless ? make_headless(o.width, o.height, err) : make_window(o.width, o.height, "keel-render " + o.view, err);
  if (!ctx) {
    std::cerr << "keel-render: " << err << '\n';
    return 4;
  }
  Renderer renderer;
  if (!renderer.init(ro, waves, err)) {
    std::cerr << "keel-render: " << err << '\n';
    return 4;
  }

  // Frame sources.
  std::vector<ScriptedContact> scripted;
  for (const auto& s : o.contacts) {
    auto c = parse_contact(s, err);
    if (!c) {
      std::cerr << "keel-render: " << err << '\n';
      return 2;
    }
    scripted.push_back(*c);
  }
  std::optional<std::vector<TimedPose>> csv;
  std::optional<TrackSet> trackset;
  if (!o.tracks_csv.empty()) {
    trackset = TrackSet::read(o.tracks_csv, err);
    if (!trackset) {
      std::cerr << "keel-render: " << err << '\n';
      return 3;
    }
  }
  std::unique_ptr<keel::net::dds::Watcher> watcher;
  if (!o.state_csv.empty()) {
    csv = read_state_csv(o.state_csv, err);
    if (!csv) {
      std::cerr << "keel-render: " << err << '\n';
      return 3;
    }
  } else if (o.frames == 0 || true) {
    if (o.frames == 0) {
      watcher = keel::net::dds::Watcher::create(o.domain, err);
      if (!watcher) {
        std::cerr << "keel-render: " << err << '\n';
        return 4;
      }
    }
  }
  Tracks tracks;
  auto make_frame = [&](double t_s, const std::vector<TimedPose>& own) {
    FrameInput in;
    in.t_s = t_s;
    in.own = interpolate(own, t_s);
    for (const auto& s : own) {
      if (s.t_s > t_s) break;
      in.own_track.push_back({s.pose.north_m, s.pose.east_m});
    }
    in.own_track.push_back({in.own.north_m, in.own.east_m});
    for (const auto& c : scripted) in.contacts.push_back(c.at(t_s));
    if (trackset) {
      for (auto& c : trackset->at(t_s)) in.contacts.push_back(std::move(c));
    }
    in.scope_raised = !o.scope_lowered;
    in.scope_az_deg = o.scope_az;
    in.scope_el_deg = o.scope_el;
    in.zoom = o.zoom;
    if (watcher) {
      apply_master(watcher->master(), in);
      for (auto& c : tracks.update(watcher->entities())) in.contacts.push_back(std::move(c));
      for (auto& c : own_weapons(watcher->flight_tracks())) in.contacts.push_back(std::move(c));
    }
    return in;
  };
  auto report = [&](const std::string& file, const FrameInput& in, const FrameStats& st) {
    nlohmann::json j;
    j["file"] = file;
    j["view"] = o.view;
    j["t_s"] = in.t_s;
    j["north_m"] = in.own.north_m;
    j["east_m"] = in.own.east_m;
    j["depth_m"] = in.own.depth_m;
    j["heading_deg"] = in.own.heading_rad / kDeg;
    j["pitch_deg"] = in.own.pitch_rad / kDeg;
    j["view_heading_deg"] = st.view_heading_deg;
    j["view_pitch_deg"] = st.view_pitch_deg;
    j["eye_up_m"] = st.eye_up_m;
    j["eye_above_wave_m"] = st.eye_above_wave_m;
    j["fov_v_deg"] = st.fov_v_deg;
    j["horizon_dip_deg"] = st.horizon_dip_deg;
    j["triangles"] = st.triangles;
    j["contact_carpets"] = st.contact_carpets;
    j["bottom_depth_m"] = st.bottom_depth_m;
    size_t weapons = 0, running = 0;
    for (const Contact& c : in.contacts) {
      if (c.weapon == OwnWeapon::kNone) continue;
      ++weapons;
      running += c.ended ? 0 : 1;
    }
    j["own_weapons"] = weapons;
    j["own_weapons_in_flight"] = running;
    j["contacts"] = in.contacts.size();
    j["sea_state"] = sea.state;
    j["hs_m"] = waves.hs_m();
    j["width"] = ctx->width();
    j["height"] = ctx->height();
    if (watcher) {
      const auto c = watcher->counts();
      j["dds"] = {{"vehicle", c.vehicle}, {"vehicle_gaps", c.vehicle_gaps}, {"master", c.master}, {"entity", c.entity}};
    }
    std::cout << j.dump() << std::endl;
  };

  // Benchmark: N frames of the chosen view, the sea moving.
  if (o.frames > 0) {
    std::vector<TimedPose> own = csv ? *csv : std::vector<TimedPose>{{0.0, Pose{0, 0, 16.0, 0, 0, 0}}};
    ctx->begin_frame();
    (void)renderer.draw(make_frame(0.0, own), ctx->width(), ctx->height());  // warm-up (shader compile)
    ctx->end_frame();
    FrameStats st;
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_s();
    for (int i = 0; i < o.frames; ++i) {
      ctx->begin_frame();
      if (o.floor) {
        glViewport(0, 0, ctx->width(), ctx->height());
        glClearColor(0.1f, 0.2f, 0.3f + 0.001f * static_cast<float>(i % 100), 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        st = FrameStats{};
      } else {
        st = renderer.draw(make_frame(0.05 * i, own), ctx->width(), ctx->height());
      }
      ctx->end_frame();
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = process_cpu_s() - cpu0;
    nlohmann::json j;
    j["frames"] = o.frames;
    j["seconds"] = secs;
    j["fps"] = o.frames / secs;
    j["cpu_ms_per_frame"] = 1000.0 * cpu / o.frames;  // every thread (llvmpipe's too)
    j["triangles"] = st.triangles;
    j["contact_carpets"] = st.contact_carpets;
    j["width"] = ctx->width();
    j["height"] = ctx->height();
    j["view"] = o.floor ? "floor" : o.view;
    j["sea_state"] = sea.state;
    j["renderer"] = ctx->renderer();
    std::cout << j.dump() << std::endl;
    return 0;
  }

  // Screenshots at simulated times.
  if (!o.screenshot.empty()) {
    std::vector<double> times = o.at;
    if (times.empty()) times.push_back(csv ? csv->back().t_s : -1.0);  // -1: the newest DDS sample
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
    for (size_t i = 0; i < times.size(); ++i) {
      std::vector<TimedPose> own;
      double t = times[i];
      if (csv) {
        own = *csv;
      } else {
        // Wait until the kernel has passed t (the frame is then interpolated between the
        // two samples around it), or for any sample when no time was given.
        for (;;) {
          own = to_timed(watcher->vehicle_history());
          if (!own.empty() && (t < 0 || own.back().t_s >= t)) break;
          if (std::chrono::steady_clock::now() > deadline) {
            std::cerr << "keel-render: no vehicle_state sample" << (t >= 0 ? " at t = " + std::to_string(t) + " s" : "")
                      << " within " << o.timeout_s << " s (is keel run publishing on this DDS domain?)\n";
            return 1;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        if (t < 0) t = own.back().t_s;
        if (!own.empty() && t < own.front().t_s) {
          std::cerr << "keel-render: t = " << t << " s is older than the samples kept (" << own.front().t_s << " s)\n";
        }
      }
      const FrameInput in = make_frame(t, own);
      ctx->begin_frame();
      const FrameStats st = renderer.draw(in, ctx->width(), ctx->height());
      ctx->end_frame();
      const Image img = read_pixels(ctx->width(), ctx->height());
      const std::string file = indexed(o.screenshot, i, times.size());
      if (!write_png(img, file, err)) {
        std::cerr << "keel-render: " << err << '\n';
        return 4;
      }
      report(file, in, st);
    }
    return 0;
  }

  // A window: DDS live (interpolated 100 ms behind the newest sample) or a CSV replayed.
  const auto wall0 = std::chrono::steady_clock::now();
  double newest = -1;
  auto newest_wall = wall0;
  while (ctx->poll()) {
    const auto now = std::chrono::steady_clock::now();
    std::vector<TimedPose> own;
    double t = 0;
    if (csv) {
      own = *csv;
      t = std::fmod(std::chrono::duration<double>(now - wall0).count(), std::max(1.0, csv->back().t_s));
    } else {
      own = to_timed(watcher->vehicle_history());
      if (own.empty()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      if (own.back().t_s != newest) {
        newest = own.back().t_s;
        newest_wall = now;
      }
      t = std::min(newest, newest + std::chrono::duration<double>(now - newest_wall).count() - 0.1);
    }
    ctx->begin_frame();
    (void)renderer.draw(make_frame(t, own), ctx->width(), ctx->height());
    ctx->end_frame();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"keel-render: the ocean, the undersea world and the periscope view of a Keel run"};
  Options o;
  app.add_option("--view", o.view, "periscope | chase | plan")->check(CLI::IsMember({"periscope", "chase", "plan"}));
  app.add_option("--screenshot", o.screenshot, "Render headless and write this PNG (with several --at: NAME-0.png, ...)");
  app.add_option("--at", o.at, "Simulated time(s) T in seconds to render (DDS: waits until the kernel has passed T)")
      ->delimiter(',');
  app.add_option("--state", o.state_csv, "Own ship from a keel batch --out CSV instead of DDS")->check(CLI::ExistingFile);
  app.add_option("--tracks", o.tracks_csv,
                 "Own weapons and contacts with their tracks from a keel batch --tracks CSV (with --state)")
      ->check(CLI::ExistingFile);
  app.add_option("--config", o.config, "Run configuration to take [sea] from (default: the embedded one)")
      ->check(CLI::ExistingFile);
  app.add_option("--sea-state", o.sea_state, "WMO sea state 0..9 (overrides [sea] state)")->check(CLI::Range(0, 9));
  app.add_option("--sea-seed", o.sea_seed, "Wave realisation (overrides [sea] seed)")->check(CLI::NonNegativeNumber);
  app.add_option("--wind-from", o.wind_from, "Wind and waves from, degrees true")->check(CLI::Range(0.0, 360.0));
  app.add_option("--width", o.width, "Pixels")->check(CLI::Range(64, 8192));
  app.add_option("--height", o.height, "Pixels")->check(CLI::Range(64, 8192));
  app.add_option("--contact", o.contacts, "TYPE,NORTH_M,EAST_M,DEPTH_M,HEADING_DEG[,SPEED_MPS] (with --state; repeat)");
  app.add_option("--scope-az", o.scope_az, "Periscope azimuth relative to the bow, deg (DDS: from the master state)");
  app.add_option("--scope-el", o.scope_el, "Periscope elevation, deg")->check(CLI::Range(-15.0, 60.0));
  app.add_option("--zoom", o.zoom, "Periscope power: 1.5 (32 deg field) .. 6 (8 deg) (DDS: from the master state)")->check(CLI::Range(1.0, 12.0));
  app.add_flag("--scope-lowered", o.scope_lowered, "Periscope lowered (eye at the top of the sail)");
  app.add_option("--bottom-depth", o.bottom, "Ocean bottom depth, m")->check(CLI::Range(5.0, 11000.0));
  app.add_option("--bottom-heightmap", o.bottom_map,
                 "Bottom relief from a grey PNG centred on the origin, north up: white raises the bottom by "
                 "--bottom-relief above --bottom-depth")
      ->check(CLI::ExistingFile);
  app.add_option("--bottom-cell", o.bottom_cell, "Heightmap: metres per pixel")->check(CLI::Range(0.5, 10000.0));
  app.add_option("--bottom-relief", o.bottom_relief, "Heightmap: metres white stands above black")
      ->check(CLI::Range(0.0, 11000.0));
  app.add_option("--plan-range", o.plan_range, "Plan view: metres from the centre to the top edge")->check(CLI::Range(50.0, 1e6));
  app.add_option("--carpet-radius", o.carpet_radius, "Wave carpet radius, m (far ocean beyond)")->check(CLI::Range(50.0, 20000.0));
  app.add_flag("--no-contact-carpets", o.no_contact_carpets,
               "No wave carpets under surfaced contacts beyond the own carpet (a far ship sits on the far ocean)");
  app.add_option("--frames", o.frames, "Benchmark: render N frames headless, print fps and triangles")->check(CLI::Range(1, 100000));
  app.add_flag("--floor", o.floor, "With --frames: only clear each frame and finish (the benchmark's floor)");
  app.add_option("--probe", o.probes, "NORTH_M,EAST_M,T_S: print the wave height there (to the last bit) and exit");
  app.add_option("--timeout", o.timeout_s, "Seconds to wait for DDS samples (screenshots)")->check(CLI::Range(0.1, 3600.0));
  app.add_option("--domain", o.domain, "DDS domain")->check(CLI::Range(0, 232));
  keel::app::cli_conventions(app, "keel-render");
  if (const int rc = keel::app::parse_cli(app, argc, argv, "keel-render"); rc >= 0) return rc;
  return run(o);
}
