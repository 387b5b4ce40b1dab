// Shared set-up for the weapons tests: the shipped figures (ssn.toml's [weapons],
// config/weapons/*.toml, config/missions/strike-1.toml), a fixed contact list, a recording
// network, and a rig that steps the weapons component on a simulated clock.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "config/toml_reader.hpp"
#include "config/vehicle_loader.hpp"
#include "config/weapons_loader.hpp"
#include "kernel/contacts.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/ownship.hpp"
#include "kernel/rejections.hpp"
#include "kernel/weapons/weapons.hpp"

#include <CppUTest/TestHarness.h>

namespace weapons_test {

using namespace keel::kernel;
using namespace keel::kernel::weapons;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kKn = 1852.0 / 3600.0;

inline std::string file_text(const std::string& path) {
  auto t = keel::config::read_file(path);
  if (!t) FAIL(("cannot read " + path).c_str());
  return t ? *t : std::string{};
}

inline WeaponsConfig shipped_config() {
  WeaponsConfig c;
  keel::config::Diagnostics diag;
  auto vf = keel::config::load_vehicle(file_text("config/vehicles/ssn.toml"), "ssn.toml", diag);
  CHECK(vf.has_value());
  if (vf) {
    CHECK(vf->has_weapons);
    c.load = vf->weapons;
  }
  CHECK(keel::config::load_torpedo_file(file_text("config/weapons/heavyweight-torpedo.toml"),
                                        "t.toml", diag, c.torpedo));
  CHECK(keel::config::load_missile_file(file_text("config/weapons/harpoon.toml"), "h.toml", diag,
                                        c.harpoon, true));
  CHECK(keel::config::load_missile_file(file_text("config/weapons/tomahawk.toml"), "k.toml", diag,
                                        c.tomahawk, false));
  const keel::dynamics::NedOrigin origin(36.9 * kDeg, -75.0 * kDeg);
  CHECK(keel::config::load_mission_file(file_text("config/missions/strike-1.toml"), "m.toml", diag,
                                        origin, c.missions[0]));
  c.missions[0].number = 1;
  c.mission_count = 1;
  if (!diag.ok()) std::printf("\n%s\n", diag.text().c_str());
  CHECK(diag.ok());
  c.enabled = true;
  return c;
}

class FakeContacts final : public ContactList, public ContactDamage {
 public:
  static constexpr size_t kCapacity = 64;
  [[nodiscard]] size_t contact_count() const noexcept override { return n; }
  bool contact(size_t i, Contact& out) const noexcept override {
    if (i >= n) return false;
    out = c[i];
    return true;
  }
  void destroyed(uint16_t, uint16_t, uint16_t entity, int64_t) noexcept override {
    for (size_t i = 0; i < n; ++i) {
      if (c[i].entity == entity) {
        c[i].destroyed = true;
        c[i].vel_ned_mps = {0, 0, 0};
      }
    }
    ++destroyed_calls;
  }
  Contact& add(uint16_t entity, bool surface, double north_m, double east_m, double course_deg,
               double speed_kn, double depth_m = 0) {
    Contact& k = c[n++];
    k = Contact{};
    k.site = 1;
    k.application = 3102;
    k.entity = entity;
    k.kind = 1;
    k.domain = surface ? 3 : 4;
    depth[n - 1] = depth_m;
    k.pos_ned_m = {north_m, east_m, down_of(north_m, east_m, depth_m)};
    k.vel_ned_mps = {speed_kn * kKn * std::cos(course_deg * kDeg),
                     speed_kn * kKn * std::sin(course_deg * kDeg), 0};
    k.marking = {'T', 'G', 'T', '\0'};
    return k;
  }
  // As the DIS table gives them: NED about a flat plane, the sea (n^2 + e^2) / 2R below it.
  static double down_of(double north_m, double east_m, double depth_m) {
    return depth_m + (north_m * north_m + east_m * east_m) / (2.0 * 6371000.0);
  }
  void advance(double dt_s) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t k = 0; k < 2; ++k) c[i].pos_ned_m[k] += c[i].vel_ned_mps[k] * dt_s;
      c[i].pos_ned_m[2] = down_of(c[i].pos_ned_m[0], c[i].pos_ned_m[1], depth[i]);
    }
  }
  std::array<Contact, kCapacity> c{};
  std::array<double, kCapacity> depth{};
  size_t n = 0;
  int destroyed_calls = 0;
};

// Records what the weapons send.
class RecordingNet final : public WeaponsNet {
 public:
  [[nodiscard]] NetEntity own_id() const noexcept override { return own; }
  uint16_t fire(const MunitionType& m, NetEntity munition, NetEntity target, const WeaponPose&,
                double, int64_t) noexcept override {
    ++fires;
    last_munition = m;
    last_munition_id = munition;
    last_target = target;
    return ++event;
  }
  void weapon_state(const MunitionType&, NetEntity, const WeaponPose&, bool destroyed,
                    int64_t) noexcept override {
    ++states;
    if (destroyed) ++final_states;
  }
  void detonation(const MunitionType&, NetEntity, NetEntity target, uint16_t ev, const WeaponPose&,
                  DetonationResult r, int64_t) noexcept override {
    ++detonations;
    last_result = r;
    last_det_target = target;
    last_event = ev;
  }
  void own_damage(uint8_t level) noexcept override { damage = level; }
  [[nodiscard]] size_t remote_detonation_count() const noexcept override { return remote.size(); }
  [[nodiscard]] bool remote_detonation(size_t i, RemoteDetonation& out) const noexcept override {
    if (i >= remote.size()) return false;
    out = remote[i];
    return true;
  }
  int fires = 0, states = 0, final_states = 0, detonations = 0;
  uint16_t event = 0, last_event = 0;
  uint8_t damage = 0;
  MunitionType last_munition{};
  NetEntity own{1, 3101, 1};  // the own ship's DIS id (weapon ids must never equal it)
  NetEntity last_target{}, last_det_target{}, last_munition_id{};
  DetonationResult last_result = DetonationResult::kDud;
  std::vector<RemoteDetonation> remote;  // reserved by the test before the run
};

struct Rig {
  explicit Rig(WeaponsConfig c = shipped_config(), double rate_hz = 10.0)
      : cfg(c), dt_s(1.0 / rate_hz) {
    own.pos_ned_m = {0, 0, 30};
    own.heading_rad = 0;
    own.speed_mps = 2.5;
    w = std::make_unique<WeaponsComponent>(cfg, ctl, own, &contacts, &contacts, &net, nullptr,
                                           nullptr, rej);
  }
  TickContext ctx() const {
    TickContext c;
    c.tick = tick;
    c.dt_ns = static_cast<int64_t>(std::llround(dt_s * 1e9));
    c.sim_time_ns = static_cast<int64_t>(tick) * c.dt_ns;
    c.dt_s = dt_s;
    return c;
  }
  void step() {
    w->step(ctx());
    contacts.advance(dt_s);
    ++tick;
    own.t_sample_ns = static_cast<int64_t>(tick) * static_cast<int64_t>(std::llround(dt_s * 1e9));
  }
  void run_s(double s) {
    const auto n = static_cast<uint64_t>(std::llround(s / dt_s));
    for (uint64_t i = 0; i < n; ++i) step();
  }
  // An event: set for one tick, then released for one (a console's momentary control).
  void press(Field f) {
    ctl.set(f, 1);
    step();
    ctl.set(f, 0);
    step();
  }
  // Tube `n`: flood, open the door (waiting out the transitions).
  void ready_tube(int n) {
    ctl.set(Field::kTube, n);
    press(Field::kTubeFlood);
    run_s(cfg.load.flood_s + 1);
    press(Field::kTubeDoorOpen);
    run_s(cfg.load.door_s + 1);
  }
  uint64_t count(const char* reason) const { return rej.count_of(reason); }

  WeaponsConfig cfg;
  double dt_s;
  ControlState ctl;
  OwnShip own;
  FakeContacts contacts;
  RecordingNet net;
  Rejections rej;
  std::unique_ptr<WeaponsComponent> w;
  uint64_t tick = 0;
};

}  // namespace weapons_test
