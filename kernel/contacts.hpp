// The contact list as the kernel's consumers (weapons, periscope, sonar) see it: every
// other entity of the exercise, dead-reckoned to the current tick, in plain data. The DIS
// component implements it over its remote entity table (net/dis/dis_contacts.hpp); scenario
// contacts enter that table as Entity State PDUs like any remote simulator's, so batch and
// live see the same list. Read on the kernel thread only; indices are stable within a tick.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace keel::kernel {

struct Contact {
  uint16_t site = 0, application = 0, entity = 0;  // DIS entity id
  uint8_t kind = 0, domain = 0;                     // DIS entity type kind, domain
  uint16_t country = 0;
  uint8_t category = 0, force_id = 0;
  std::array<char, 12> marking{};                   // NUL-terminated ASCII
  std::array<double, 3> pos_ned_m{};                // about the run's NED origin (down = depth)
  std::array<double, 3> vel_ned_mps{};
  uint32_t appearance = 0;
  bool destroyed = false;                           // appearance damage = destroyed

  [[nodiscard]] std::string_view marking_view() const noexcept {
    size_t n = 0;
    while (n < marking.size() && marking[n] != '\0') ++n;
    return {marking.data(), n};
  }
  // DIS domain 3 = surface, 2 = air, 4 = subsurface, 1 = land (SISO-REF-010).
  [[nodiscard]] bool surface() const noexcept { return kind == 1 && domain == 3; }
};

class ContactList {
 public:
  virtual ~ContactList() = default;
  [[nodiscard]] virtual size_t contact_count() const noexcept = 0;
  // Fills `out` with contact i (0 <= i < contact_count()); false when out of range.
  virtual bool contact(size_t i, Contact& out) const noexcept = 0;
};

// Where a weapon reports a contact it destroyed (a scenario contact, simulated by Keel
// itself: it stops and shows damage = destroyed from then on). Contacts of other
// simulators decide their own damage from the Detonation PDU. Kernel thread only.
class ContactDamage {
 public:
  virtual ~ContactDamage() = default;
  virtual void destroyed(uint16_t site, uint16_t application, uint16_t entity, int64_t t_ns) noexcept = 0;
};

}  // namespace keel::kernel
