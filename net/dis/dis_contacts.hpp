// The DIS entity table as a kernel::ContactList (kernel/contacts.hpp): every remote entity
// (other simulators' and scenario contacts, which enter as Entity State PDUs) with its
// dead-reckoned NED position and its velocity in NED. Read-only, no allocation.
#pragma once

#include "dynamics/frames.hpp"
#include "kernel/contacts.hpp"
#include "net/dis/entity_table.hpp"

namespace keel::net::dis {

class DisContacts final : public kernel::ContactList {
 public:
  DisContacts(const EntityTable& table, const dynamics::NedOrigin& origin) noexcept
      : table_(table), origin_(origin) {}
  [[nodiscard]] size_t contact_count() const noexcept override { return table_.size(); }
  bool contact(size_t i, kernel::Contact& out) const noexcept override;

 private:
  const EntityTable& table_;
  dynamics::NedOrigin origin_;
};

// One entity as a contact (velocity: the DR linear velocity, world or body axes by algorithm).
void contact_of(const EntityTable& table, size_t i, const dynamics::NedOrigin& origin, kernel::Contact& out) noexcept;

}  // namespace keel::net::dis
