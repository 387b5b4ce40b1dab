// The DIS entity table as the sensors' contact list (kernel/sensors/contacts.hpp): every
// remote entity (other simulators' and scenario contacts, which enter as Entity State PDUs)
// with its dead-reckoned NED position and its velocity in NED. Read-only, no allocation.
#pragma once

#include "dynamics/frames.hpp"
#include "kernel/sensors/contacts.hpp"
#include "net/dis/entity_table.hpp"

namespace keel::net::dis {

class DisContacts final : public kernel::sensors::ContactList {
 public:
  DisContacts(const EntityTable& table, const dynamics::NedOrigin& origin) noexcept
      : table_(table), origin_(origin) {}
  [[nodiscard]] size_t size() const noexcept override { return table_.size(); }
  [[nodiscard]] kernel::sensors::Contact at(size_t i) const noexcept override;

 private:
  const EntityTable& table_;
  dynamics::NedOrigin origin_;
};

// One entity as a contact (velocity: the DR linear velocity, world or body axes by algorithm).
[[nodiscard]] kernel::sensors::Contact contact_of(const RemoteEntity& e, const dynamics::NedOrigin& origin) noexcept;

}  // namespace keel::net::dis
