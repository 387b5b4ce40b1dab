// The remote entity table: the contact list of other simulators' entities, filled from their
// Entity State PDUs and dead-reckoned every tick. Fixed capacity chosen at configure
// (>= 10,000); storage is allocated once in the constructor, never in the run phase.
//
// Contract
//  - update(): inserts or refreshes an entity from a decoded ES PDU received at sim time
//    t_ns. A new entity when the table is full is refused (returns kFull; the caller counts
//    "dis.table_full"). An older PDU of a known entity (its relative timestamp behind the
//    last one by less than half an hour) is ignored as out of order, unless (resync) no
//    update was accepted for resync_ns, or it is the resync_updates-th consecutive PDU of
//    one consistent earlier timeline (each not behind the one before): a peer that
//    restarted, or one PDU forged far ahead, never locks an entity (net/dis/README.md).
//  - step(t_ns): dead-reckons every entity to t_ns and drops those not refreshed within the
//    timeout (2.4 x heartbeat by default). Cost is O(count), no allocation. The per-tick
//    state is kept apart from the ~700-byte entity records: positions live in parallel
//    arrays (structure of arrays: p0, v, a, update time in; ECEF and NED positions out), so a
//    tick streams ~130 bytes an entity over plain arrays instead of ~700; the world-axes
//    algorithms 0-5 take that loop, the body-axes ones (6-9) their own pass. Orientation is
//    dead-reckoned on demand (r_ecef_from_body(): the readers that need it look at a few
//    entities a tick), from the same state and time, so it is what step() would have given.
//    Results are bit-identical to dead_reckon() + NedOrigin::ned_from_ecef()
//    (tests/net/dis_entity_table_test.cpp).
//  - Readers (periscope, weapons) see entities by index 0..size()-1 through const access;
//    the order is deterministic (a function of the inputs), but indices change when an
//    entity is dropped (the last entity moves into the hole).
//  - State hash: a running digest over every update and drop (id, tick time, PDU fields) plus
//    the count; dead-reckoned positions are functions of those and of time, so they are
//    covered without hashing 10,000 entities per tick.
#pragma once

#include <cstddef>
#include <climits>
#include <cstdint>
#include <limits>
#include <vector>

#include "dynamics/frames.hpp"
#include "kernel/state_hash.hpp"
#include "kernel/status.hpp"
#include "net/dis/dead_reckoning.hpp"
#include "net/dis/pdu.hpp"

namespace keel::net::dis {

struct RemoteEntity {
  EntityId id;
  EntityType type;
  uint8_t force_id = 0;
  uint8_t exercise = 0;
  Marking marking;
  uint32_t appearance = 0;
  uint32_t capabilities = 0;
  uint32_t last_timestamp = 0;  // the last PDU's DIS timestamp
  int64_t t_update_ns = 0;      // sim time the last PDU was taken in
  uint64_t updates = 0;
  uint32_t alt_timestamp = 0;  // the last refused (older-timeline) PDU's timestamp
  uint32_t alt_count = 0;      // consecutive consistent refused PDUs on that timeline
  DrState dr;
  DrCache dr_cache;
  // The dead-reckoned values (EntityTable::pos_ecef(), pos_ned(), r_ecef_from_body()) are
  // at the last step()'s time, or at t_update_ns if no step() came after the update.
  uint64_t steps_at_update = 0;  // the table's step count when this update was taken
  // The sender's timestamp extrapolated to now (seconds past its hour), for cross-checks.
  [[nodiscard]] double sender_time_s(int64_t now_ns) const noexcept {
    return timestamp_seconds_past_hour(last_timestamp) + static_cast<double>(now_ns - t_update_ns) * 1e-9;
  }
};

class EntityTable {
 public:
  static constexpr size_t kMinCapacity = 10'000;
  static constexpr size_t kMaxCapacity = 1u << 20;

  // Configure phase: allocates capacity entities and the index.
  EntityTable(size_t capacity, int64_t timeout_ns, const dynamics::NedOrigin& origin,
              int64_t resync_ns = 1'000'000'000, uint32_t resync_updates = 3);

  [[nodiscard]] Status update(const EntityState& es, int64_t t_ns) noexcept;
  void step(int64_t t_ns) noexcept;
  // Removes every entity (exercise reset). Run-phase safe.
  void clear() noexcept;

  [[nodiscard]] size_t size() const noexcept { return count_; }
  [[nodiscard]] size_t capacity() const noexcept { return entities_.size(); }
  [[nodiscard]] const RemoteEntity& operator[](size_t i) const noexcept { return entities_[i]; }
  // nullptr when absent.
  [[nodiscard]] const RemoteEntity* find(const EntityId& id) const noexcept;
  // Dead-reckoned now (after the last step() or the entity's update): by index or by the
  // entity (a reference from operator[] or find()).
  [[nodiscard]] Vec3 pos_ecef(size_t i) const noexcept { return {px_[i], py_[i], pz_[i]}; }
  [[nodiscard]] Vec3 pos_ned(size_t i) const noexcept { return {nx_[i], ny_[i], nz_[i]}; }  // about the origin
  [[nodiscard]] Mat3 r_ecef_from_body(size_t i) const noexcept;
  // Seconds from the entity's update to the time its dead-reckoned values are at (the t
  // that r_ecef_from_body() reckons over).
  [[nodiscard]] double dr_elapsed_s(size_t i) const noexcept;
  [[nodiscard]] size_t index_of(const RemoteEntity& e) const noexcept {
    return static_cast<size_t>(&e - entities_.data());
  }
  [[nodiscard]] Vec3 pos_ecef(const RemoteEntity& e) const noexcept { return pos_ecef(index_of(e)); }
  [[nodiscard]] Vec3 pos_ned(const RemoteEntity& e) const noexcept { return pos_ned(index_of(e)); }
  [[nodiscard]] Mat3 r_ecef_from_body(const RemoteEntity& e) const noexcept { return r_ecef_from_body(index_of(e)); }

  [[nodiscard]] uint64_t inserted() const noexcept { return inserted_; }
  [[nodiscard]] uint64_t timed_out() const noexcept { return timed_out_; }
  [[nodiscard]] uint64_t out_of_order() const noexcept { return out_of_order_; }
  [[nodiscard]] uint64_t resynced() const noexcept { return resynced_; }
  void hash_state(kernel::StateHasher& h) const noexcept;

 private:
  static constexpr uint32_t kEmpty = 0xFFFFFFFFu;
  [[nodiscard]] size_t home(const EntityId& id) const noexcept;
  [[nodiscard]] size_t slot_of(const EntityId& id) const noexcept;  // index_ slot or npos
  void erase_slot(size_t slot) noexcept;
  void remove_at(size_t i) noexcept;
  void dead_reckon_one(size_t i, int64_t t_ns) noexcept;  // the full formulas (any algorithm)
  void set_hot(size_t i) noexcept;                          // the SoA inputs from entities_[i]
  void move_hot(size_t to, size_t from) noexcept;

  std::vector<RemoteEntity> entities_;  // dense [0, count_)
  // Structure of arrays, dense [0, count_) like entities_ (see the contract above).
  std::vector<int64_t> t_upd_;                                   // entities_[i].t_update_ns
  std::vector<double> p0x_, p0y_, p0z_, vx_, vy_, vz_, ax_, ay_, az_;  // world-axes terms (0 if unused)
  std::vector<double> px_, py_, pz_, nx_, ny_, nz_;              // out: ECEF and NED positions
  std::vector<uint8_t> alg_;                                     // entities_[i].dr.algorithm
  std::vector<double> t_upd_d_;  // t_upd_ as doubles (exact below kExactNs)
  std::vector<double> dt_wide_;  // step()'s scratch when a time is not exact as a double
  static constexpr int64_t kExactNs = int64_t{1} << 53;
  int64_t oldest_upd_ns_ = std::numeric_limits<int64_t>::max();  // <= every t_upd_ (timeouts)
  bool wide_times_ = false;  // an update time at or beyond kExactNs was taken in (sticky)
  bool body_seen_ = false;   // a body-axes entity was taken in since step() last found none
  int64_t step_ns_ = INT64_MIN;                                  // the last step()'s time
  uint64_t steps_ = 0;                                           // step() calls so far
  std::vector<uint32_t> index_;         // open addressing, linear probing -> entity index
  size_t mask_ = 0;
  size_t count_ = 0;
  int64_t timeout_ns_;
  int64_t resync_ns_;
  uint32_t resync_updates_;
  dynamics::NedOrigin origin_;
  uint64_t digest_ = kernel::StateHasher::kOffset;
  uint64_t inserted_ = 0, timed_out_ = 0, out_of_order_ = 0, resynced_ = 0;
};

}  // namespace keel::net::dis
