// Shared set-up for the sensors tests: the shipped figures (ssn.toml's [periscope],
// config/sensors/sonar.toml), a fixed contact list, own-ship states.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "config/sensors_loader.hpp"
#include "config/toml_reader.hpp"
#include "config/vehicle_loader.hpp"
#include "kernel/ownship.hpp"
#include "kernel/sensors/contacts.hpp"
#include "kernel/sensors/sensors_config.hpp"

#include <CppUTest/TestHarness.h>

namespace sensors_test {

using keel::kernel::OwnShip;
using keel::kernel::Contact;
using keel::kernel::sensors::ContactType;
using keel::kernel::sensors::SensorsConfig;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kKn = 1852.0 / 3600.0;
constexpr ContactType kMerchant{1, 3, 225, 17, 0, 0, 0};
constexpr ContactType kFrigate{1, 3, 225, 50, 0, 0, 0};
constexpr ContactType kQuietSub{1, 4, 222, 5, 0, 0, 0};

inline std::string file_text(const std::string& path) {
  auto t = keel::config::read_file(path);
  if (!t) FAIL(("cannot read " + path).c_str());
  return t ? *t : std::string{};
}

// The shipped figures: the SSN's periscope and the sensors file.
inline SensorsConfig shipped_config() {
  SensorsConfig c;
  keel::config::Diagnostics diag;
  auto vf = keel::config::load_vehicle(file_text("config/vehicles/ssn.toml"), "ssn.toml", diag);
  if (vf) c.periscope = vf->periscope;
  CHECK(keel::config::load_sensors_file(file_text("config/sensors/sonar.toml"), "sonar.toml", diag, c));
  if (!diag.ok()) std::printf("\n%s\n", diag.text().c_str());
  CHECK(diag.ok());
  CHECK(c.periscope.present);
  c.environment.visibility_m = 20'000;
  return c;
}

class FakeContacts final : public keel::kernel::ContactList {
 public:
  static constexpr size_t kCapacity = 64;
  [[nodiscard]] size_t contact_count() const noexcept override { return n; }
  bool contact(size_t i, Contact& out) const noexcept override {
    if (i >= n) return false;
    out = c[i];
    return true;
  }
  // A contact at (range, true bearing) from (north, east), on a course at a speed.
  Contact& add(uint64_t id, ContactType type, double north_m, double east_m, double course_deg = 0,
               double speed_kn = 0, double depth_m = 0) {
    Contact& k = c[n++];
    k = Contact{};
    k.site = static_cast<uint16_t>(id >> 32);
    k.application = static_cast<uint16_t>(id >> 16);
    k.entity = static_cast<uint16_t>(id);
    k.kind = type.kind;
    k.domain = type.domain;
    k.country = type.country;
    k.category = type.category;
    k.pos_ned_m = {north_m, east_m, depth_m};
    k.vel_ned_mps = {speed_kn * kKn * std::cos(course_deg * kDeg), speed_kn * kKn * std::sin(course_deg * kDeg), 0};
    return k;
  }
  Contact& add_polar(uint64_t id, ContactType type, const OwnShip& from, double range_m, double bearing_deg) {
    return add(id, type, from.pos_ned_m[0] + range_m * std::cos(bearing_deg * kDeg),
               from.pos_ned_m[1] + range_m * std::sin(bearing_deg * kDeg));
  }
  // Moves every contact by its velocity.
  void advance(double dt_s) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t k = 0; k < 3; ++k) c[i].pos_ned_m[k] += c[i].vel_ned_mps[k] * dt_s;
    }
  }
  std::array<Contact, kCapacity> c{};
  size_t n = 0;
};

inline OwnShip own_at(double north_m, double east_m, double depth_m, double heading_deg, double speed_kn = 0) {
  OwnShip o;
  o.pos_ned_m = {north_m, east_m, depth_m};
  o.heading_rad = heading_deg * kDeg;
  o.speed_mps = speed_kn * kKn;
  o.vel_ned_mps = {o.speed_mps * std::cos(o.heading_rad), o.speed_mps * std::sin(o.heading_rad), 0};
  return o;
}

}  // namespace sensors_test
