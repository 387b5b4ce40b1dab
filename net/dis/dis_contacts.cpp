#include "net/dis/dis_contacts.hpp"

namespace keel::net::dis {

kernel::sensors::Contact contact_of(const RemoteEntity& e, const dynamics::NedOrigin& origin) noexcept {
  kernel::sensors::Contact c;
  c.id = kernel::sensors::contact_id(e.id.site, e.id.application, e.id.entity);
  c.type = {e.type.kind, e.type.domain, e.type.country, e.type.category,
            e.type.subcategory, e.type.specific, e.type.extra};
  c.pos_ned_m = {e.pos_ned_m.x(), e.pos_ned_m.y(), e.pos_ned_m.z()};
  Vec3 v_ecef = e.dr.v0_mps;
  if (e.dr.algorithm == 1) {
    v_ecef = Vec3::Zero();
  } else if (dr_body_axes(e.dr.algorithm)) {
    v_ecef = e.r_ecef_from_body * e.dr.v0_mps;
  }
  const Vec3 v = origin.vec_ned_from_ecef(v_ecef);
  c.vel_ned_mps = {v.x(), v.y(), v.z()};
  return c;
}

kernel::sensors::Contact DisContacts::at(size_t i) const noexcept { return contact_of(table_[i], origin_); }

}  // namespace keel::net::dis
