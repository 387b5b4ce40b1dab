// Scenario contacts (config/scenario.hpp [[contacts]]) as an InputSource: Keel simulates each
// contact (position, course, speed, an optional route of waypoints, a depth) and puts it on
// the exercise as DIS Entity State PDUs, pushed as kDisPdu inputs in the drain phase. They are
// logged and decoded by the DIS component like any remote simulator's PDUs, so batch and live
// runs see the same contact list and a replay needs no scenario (the PDUs are in the log).
//
// Each contact sends every heartbeat_s (DR algorithm 2, FPW: world-axis velocity) and at once
// when its state changes: a new route leg, or destroyed (ContactDamage: a Keel weapon hit it),
// after which it stops and shows damage = destroyed (general appearance bits 3-4 = 3).
// Entity ids: [dis] site, application + 1, entity 1, 2, ... in file order.
// Run phase (poll, destroyed): no allocation; one encode buffer, fixed contact state.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "config/scenario.hpp"
#include "dynamics/frames.hpp"
#include "kernel/contacts.hpp"
#include "kernel/input.hpp"
#include "net/dis/config.hpp"
#include "net/dis/pdu.hpp"

namespace keel::app {

class ScenarioContacts final : public kernel::InputSource, public kernel::ContactDamage {
 public:
  static constexpr uint8_t kChannel = 9;
  ScenarioContacts(const std::vector<config::ScenarioContact>& contacts,
                   const net::dis::DisConfig& dis, const dynamics::NedOrigin& origin);

  void poll(uint64_t tick, int64_t sim_time_ns, kernel::InputBatch& batch) noexcept override;
  [[nodiscard]] bool exhausted() const noexcept override { return true; }  // never holds a run open
  void destroyed(uint16_t site, uint16_t application, uint16_t entity,
                 int64_t t_ns) noexcept override;

  [[nodiscard]] size_t size() const noexcept { return state_.size(); }
  [[nodiscard]] net::dis::EntityId id(size_t i) const noexcept { return state_[i].id; }
  [[nodiscard]] bool is_destroyed(size_t i) const noexcept { return state_[i].destroyed; }

 private:
  struct State {
    net::dis::EntityId id;
    net::dis::EntityType type;
    uint8_t force_id = 2;
    std::array<char, 12> marking{};
    double north_m = 0, east_m = 0, depth_m = 0;
    double heading_rad = 0, speed_mps = 0, turn_rate_rps = 0, sent_heading_rad = 0;
    int64_t heartbeat_ns = 0, next_ns = 0, last_ns = 0;
    std::vector<std::pair<double, double>> route;  // sized at configure
    size_t next_wp = 0;
    bool destroyed = false, changed = true, started = false;
  };
  void advance(State& s, int64_t t_ns) noexcept;
  [[nodiscard]] size_t encode(const State& s, int64_t t_ns) noexcept;

  std::vector<State> state_;
  net::dis::DisConfig dis_;
  dynamics::NedOrigin origin_;
  std::array<uint8_t, 256> buf_{};
};

}  // namespace keel::app
