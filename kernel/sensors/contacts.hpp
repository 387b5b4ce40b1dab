// What the sensors take from the contact list (kernel/contacts.hpp: every other entity of
// the exercise, remote simulators' and scenario contacts, as plain data): a contact's
// identity and its type for the type table.
#pragma once

#include <cstdint>

#include "kernel/contacts.hpp"

namespace keel::kernel::sensors {

// A DIS entity type (SISO-REF-010): kind.domain.country.category.subcategory.specific.extra.
struct ContactType {
  uint8_t kind = 0, domain = 0;
  uint16_t country = 0;
  uint8_t category = 0, subcategory = 0, specific = 0, extra = 0;
};

[[nodiscard]] constexpr uint64_t contact_id(uint16_t site, uint16_t application, uint16_t entity) noexcept {
  return (uint64_t{site} << 32) | (uint64_t{application} << 16) | uint64_t{entity};
}
[[nodiscard]] constexpr uint64_t id_of(const Contact& c) noexcept {
  return contact_id(c.site, c.application, c.entity);
}
// The contact list carries kind.domain.country.category (the rest reads as 0).
[[nodiscard]] constexpr ContactType type_of(const Contact& c) noexcept {
  return {c.kind, c.domain, c.country, c.category, 0, 0, 0};
}

}  // namespace keel::kernel::sensors
