#include "net/dis/dis_weapons.hpp"

#include <cmath>

namespace keel::net::dis {

namespace w = kernel::weapons;

namespace {
constexpr double kEarthRadiusM = 6371000.0;
EntityId id_of(const w::NetEntity& e) noexcept { return {e.site, e.application, e.entity}; }
MunitionDescriptor descriptor_of(const w::MunitionType& m) noexcept {
  MunitionDescriptor d;
  d.munition = {m.kind, m.domain, m.country, m.category, m.subcategory, m.specific, m.extra};
  d.warhead = m.warhead;
  d.fuse = m.fuse;
  d.quantity = 1;
  d.rate = 0;
  return d;
}
Vec3f to_f(const dynamics::Vec3& v) noexcept {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
Vec3d to_d(const dynamics::Vec3& v) noexcept { return {v.x(), v.y(), v.z()}; }
}  // namespace

dynamics::Vec3 DisWeapons::ecef_of(double north_m, double east_m, double up_m) const noexcept {
  const double drop = (north_m * north_m + east_m * east_m) / (2.0 * kEarthRadiusM);
  return origin_.ecef_from_ned(dynamics::Vec3(north_m, east_m, -up_m + drop));
}

void DisWeapons::frame_of(const dynamics::Vec3& ecef, double& north_m, double& east_m,
                          double& up_m) const noexcept {
  const dynamics::Vec3 ned = origin_.ned_from_ecef(ecef);
  north_m = ned.x();
  east_m = ned.y();
  up_m = -(ned.z() - (north_m * north_m + east_m * east_m) / (2.0 * kEarthRadiusM));
}

w::NetEntity DisWeapons::own_id() const noexcept {
  const EntityId& id = dis_.config().id;
  return {id.site, id.application, id.entity};
}

uint16_t DisWeapons::fire(const w::MunitionType& m, w::NetEntity munition, w::NetEntity target,
                          const w::WeaponPose& at, double range_m, int64_t t_ns) noexcept {
  FireRequest f;
  f.target = id_of(target);
  f.munition = id_of(munition);
  f.descriptor = descriptor_of(m);
  f.location_ecef_m = to_d(ecef_of(at.north_m, at.east_m, at.up_m));
  f.velocity_ecef_mps = to_f(
      origin_.vec_ecef_from_ned(dynamics::Vec3(at.vel_north_mps, at.vel_east_mps, -at.vel_up_mps)));
  f.range_m = static_cast<float>(range_m);
  EventId e;
  dis_.send_fire_at(f, t_ns, e);
  return e.event;
}

void DisWeapons::weapon_state(const w::MunitionType& m, w::NetEntity munition,
                              const w::WeaponPose& at, bool destroyed, int64_t t_ns) noexcept {
  EntityState& es = es_;
  es = EntityState{};
  es.id = id_of(munition);
  es.force_id = dis_.config().force_id;
  es.type = {m.kind, m.domain, m.country, m.category, m.subcategory, m.specific, m.extra};
  es.alt_type = es.type;
  const dynamics::Vec3 pos = ecef_of(at.north_m, at.east_m, at.up_m);
  es.location_m = to_d(pos);
  const dynamics::Vec3 v_ned(at.vel_north_mps, at.vel_east_mps, -at.vel_up_mps);
  es.velocity_mps = to_f(origin_.vec_ecef_from_ned(v_ned));
  // Orientation relative to ECEF at the weapon's own latitude and longitude.
  const dynamics::Geodetic g = dynamics::ecef_to_geodetic(pos);
  const dynamics::Euler e =
      dynamics::dis_euler_from_ned(g.lat_rad, g.lon_rad, {0.0, at.pitch_rad, at.heading_rad});
  es.orientation = {static_cast<float>(e.heading_rad), static_cast<float>(e.pitch_rad),
                    static_cast<float>(e.roll_rad)};
  es.appearance = destroyed ? (3u << 3) : 0u;  // general appearance: damage destroyed at its end
  es.dr.algorithm = 2;                         // DRM(F,P,W): constant velocity, world axes
  es.marking.set(m.domain == 7 ? "TORPEDO" : "MISSILE");
  dis_.send_entity_state(es, t_ns);
}

void DisWeapons::detonation(const w::MunitionType& m, w::NetEntity munition, w::NetEntity target,
                            uint16_t event, const w::WeaponPose& at, w::DetonationResult result,
                            int64_t t_ns) noexcept {
  DetonationRequest d;
  const EntityId me = dis_.config().id;
  d.event = {me.site, me.application, event};
  d.target = id_of(target);
  d.munition = id_of(munition);
  d.descriptor = descriptor_of(m);
  d.location_ecef_m = to_d(ecef_of(at.north_m, at.east_m, at.up_m));
  d.velocity_ecef_mps = to_f(
      origin_.vec_ecef_from_ned(dynamics::Vec3(at.vel_north_mps, at.vel_east_mps, -at.vel_up_mps)));
  d.result = static_cast<DetonationResult>(static_cast<uint8_t>(result));
  dis_.send_detonation_at(d, t_ns);
}

bool DisWeapons::remote_detonation(size_t i, w::RemoteDetonation& out) const noexcept {
  if (i >= dis_.remote_detonation_count()) return false;
  const auto& r = dis_.remote_detonation(i);
  out.firing = {r.firing.site, r.firing.application, r.firing.entity};
  frame_of(dynamics::Vec3(r.location_ecef_m.x, r.location_ecef_m.y, r.location_ecef_m.z),
           out.north_m, out.east_m, out.up_m);
  out.result = r.result;
  return true;
}

}  // namespace keel::net::dis
