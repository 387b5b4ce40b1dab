#include "net/dis/dis_contacts.hpp"

namespace keel::net::dis {

void contact_of(const EntityTable& table, size_t at, const dynamics::NedOrigin& origin, kernel::Contact& c) noexcept {
  const RemoteEntity& e = table[at];
  c.site = e.id.site;
  c.application = e.id.application;
  c.entity = e.id.entity;
  c.kind = e.type.kind;
  c.domain = e.type.domain;
  c.country = e.type.country;
  c.category = e.type.category;
  c.force_id = e.force_id;
  c.marking = {};
  for (size_t i = 0; i < e.marking.chars.size() && i + 1 < c.marking.size(); ++i) c.marking[i] = e.marking.chars[i];
  const Vec3 ned = table.pos_ned(at);
  c.pos_ned_m = {ned.x(), ned.y(), ned.z()};
  Vec3 v_ecef = e.dr.v0_mps;
  if (e.dr.algorithm == 1) {
    v_ecef = Vec3::Zero();
  } else if (dr_body_axes(e.dr.algorithm)) {
    v_ecef = table.r_ecef_from_body(at) * e.dr.v0_mps;
  }
  const Vec3 v = origin.vec_ned_from_ecef(v_ecef);
  c.vel_ned_mps = {v.x(), v.y(), v.z()};
  c.appearance = e.appearance;
  c.destroyed = ((e.appearance >> 3) & 0x3u) == 3u;  // damage: destroyed (SISO-REF-010 general appearance)
}

bool DisContacts::contact(size_t i, kernel::Contact& out) const noexcept {
  if (i >= table_.size()) return false;
  contact_of(table_, i, origin_, out);
  return true;
}

}  // namespace keel::net::dis
