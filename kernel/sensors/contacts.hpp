// The contact list as the sensors see it: every other vehicle in the exercise (remote DIS
// entities and scenario contacts, which enter the kernel as DIS Entity States) as plain
// data. The kernel knows no DIS: net/dis implements ContactList over its entity table
// (net/dis/dis_contacts.hpp), tests implement it over a fixed array.
//
// Contract: size() and at() are called in the step phase of the kernel thread, after the
// DIS component has dead-reckoned its table to this tick; they never allocate or block.
// Indices are only stable within one tick; the `id` is the identity across ticks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace keel::kernel::sensors {

// A DIS entity type (SISO-REF-010): kind.domain.country.category.subcategory.specific.extra.
struct ContactType {
  uint8_t kind = 0, domain = 0;
  uint16_t country = 0;
  uint8_t category = 0, subcategory = 0, specific = 0, extra = 0;
};

struct Contact {
  uint64_t id = 0;  // (site << 32) | (application << 16) | entity
  ContactType type{};
  std::array<double, 3> pos_ned_m{};    // about the run's NED origin; down < 0 above the sea
  std::array<double, 3> vel_ned_mps{};  // north, east, down
};

[[nodiscard]] constexpr uint64_t contact_id(uint16_t site, uint16_t application, uint16_t entity) noexcept {
  return (uint64_t{site} << 32) | (uint64_t{application} << 16) | uint64_t{entity};
}

class ContactList {
 public:
  virtual ~ContactList() = default;
  [[nodiscard]] virtual size_t size() const noexcept = 0;
  [[nodiscard]] virtual Contact at(size_t i) const noexcept = 0;
};

}  // namespace keel::kernel::sensors
