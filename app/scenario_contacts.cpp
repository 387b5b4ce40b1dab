#include "app/scenario_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "config/weapons_loader.hpp"

namespace keel::app {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kKn = 1852.0 / 3600.0;
constexpr double kEarthRadiusM = 6371000.0;
constexpr double kCaptureM = 100.0;  // a route waypoint is reached within this distance
double wrap_pi(double a) noexcept {
  a = std::fmod(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  return a;
}
}  // namespace

ScenarioContacts::ScenarioContacts(const std::vector<config::ScenarioContact>& contacts,
                                   const net::dis::DisConfig& dis,
                                   const dynamics::NedOrigin& origin)
    : dis_(dis), origin_(origin) {
  state_.reserve(contacts.size());
  uint16_t n = 0;
  for (const auto& c : contacts) {
    State s;
    s.id = {dis.id.site, static_cast<uint16_t>(dis.id.application + 1), ++n};
    s.type = {static_cast<uint8_t>(c.type[0]),  static_cast<uint8_t>(c.type[1]),
              static_cast<uint16_t>(c.type[2]), static_cast<uint8_t>(c.type[3]),
              static_cast<uint8_t>(c.type[4]),  static_cast<uint8_t>(c.type[5]),
              static_cast<uint8_t>(c.type[6])};
    s.force_id = c.force_id;
    for (size_t i = 0; i < c.marking.size() && i + 1 < s.marking.size(); ++i)
      s.marking[i] = c.marking[i];
    if (c.has_latlon) {
      config::ned_of(origin, c.lat_deg, c.lon_deg, s.north_m, s.east_m);
    } else {
      s.north_m = c.north_m;
      s.east_m = c.east_m;
    }
    s.depth_m = c.depth_m;
    s.heading_rad = c.course_deg * kDeg;
    s.speed_mps = c.speed_kn * kKn;
    s.turn_rate_rps = c.turn_rate_deg_s * kDeg;
    s.heartbeat_ns = static_cast<int64_t>(std::llround(c.heartbeat_s * 1e9));
    s.route = c.waypoints;
    state_.push_back(std::move(s));
  }
}

void ScenarioContacts::destroyed(uint16_t site, uint16_t application, uint16_t entity,
                                 int64_t t_ns) noexcept {
  for (auto& s : state_) {
    if (s.id.site == site && s.id.application == application && s.id.entity == entity &&
        !s.destroyed) {
      advance(s, t_ns);
      s.destroyed = true;
      s.speed_mps = 0;
      s.changed = true;
    }
  }
}

void ScenarioContacts::advance(State& s, int64_t t_ns) noexcept {
  if (!s.started) {
    s.started = true;
    s.last_ns = t_ns;
    return;
  }
  const double dt = static_cast<double>(t_ns - s.last_ns) * 1e-9;
  if (dt <= 0) return;
  s.last_ns = t_ns;
  if (s.destroyed) return;
  if (s.next_wp < s.route.size()) {
    const auto [wn, we] = s.route[s.next_wp];
    if (std::hypot(wn - s.north_m, we - s.east_m) <= kCaptureM) {
      ++s.next_wp;
      s.changed = true;
    } else {
      const double want = std::atan2(we - s.east_m, wn - s.north_m);
      const double err = wrap_pi(want - s.heading_rad);
      const double step = std::clamp(err, -s.turn_rate_rps * dt, s.turn_rate_rps * dt);
      s.heading_rad = std::fmod(s.heading_rad + step + 2.0 * kPi, 2.0 * kPi);
    }
  }
  s.north_m += s.speed_mps * std::cos(s.heading_rad) * dt;
  s.east_m += s.speed_mps * std::sin(s.heading_rad) * dt;
}

size_t ScenarioContacts::encode(const State& s, int64_t t_ns) noexcept {
  net::dis::EntityState es;
  es.header.version = dis_.version;
  es.header.exercise = dis_.exercise;
  es.header.timestamp = net::dis::timestamp_from_ns(t_ns, false);
  es.id = s.id;
  es.force_id = s.force_id;
  es.type = s.type;
  es.alt_type = s.type;
  const double drop = (s.north_m * s.north_m + s.east_m * s.east_m) / (2.0 * kEarthRadiusM);
  const dynamics::Vec3 pos =
      origin_.ecef_from_ned(dynamics::Vec3(s.north_m, s.east_m, s.depth_m + drop));
  es.location_m = {pos.x(), pos.y(), pos.z()};
  const dynamics::Vec3 v = origin_.vec_ecef_from_ned(dynamics::Vec3(
      s.speed_mps * std::cos(s.heading_rad), s.speed_mps * std::sin(s.heading_rad), 0.0));
  es.velocity_mps = {static_cast<float>(v.x()), static_cast<float>(v.y()),
                     static_cast<float>(v.z())};
  const dynamics::Geodetic g = dynamics::ecef_to_geodetic(pos);
  const dynamics::Euler e =
      dynamics::dis_euler_from_ned(g.lat_rad, g.lon_rad, {0.0, 0.0, s.heading_rad});
  es.orientation = {static_cast<float>(e.heading_rad), static_cast<float>(e.pitch_rad),
                    static_cast<float>(e.roll_rad)};
  es.appearance = s.destroyed ? (3u << 3) : 0u;
  es.dr.algorithm = 2;  // DRM(F,P,W)
  es.marking.set(std::string_view(s.marking.data()));
  return net::dis::encode(es, buf_);
}

void ScenarioContacts::poll(uint64_t /*tick*/, int64_t sim_time_ns,
                            kernel::InputBatch& batch) noexcept {
  for (auto& s : state_) {
    advance(s, sim_time_ns);
    // Dead reckoning holds a straight line: a turn of more than 2 deg since the last PDU sends one.
    const bool turned = std::fabs(wrap_pi(s.heading_rad - s.sent_heading_rad)) > 2.0 * kDeg;
    if (!s.changed && !turned && sim_time_ns < s.next_ns) continue;
    const size_t n = encode(s, sim_time_ns);
    if (n == 0) continue;
    if (batch.push(kernel::InputKind::kDisPdu, kChannel, sim_time_ns,
                   std::span<const uint8_t>(buf_.data(), n)) != Status::kOk) {
      return;  // the batch is full: the rest next tick
    }
    s.changed = false;
    s.sent_heading_rad = s.heading_rad;
    s.next_ns = sim_time_ns + s.heartbeat_ns;
  }
}

}  // namespace keel::app
