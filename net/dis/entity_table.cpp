// Remote entity table (see entity_table.hpp).
#include "net/dis/entity_table.hpp"

#include <stdexcept>

namespace keel::net::dis {

namespace {
constexpr size_t kNpos = static_cast<size_t>(-1);

uint64_t mix(uint64_t x) noexcept {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}
// True when DIS timestamp `ts` is behind `ref` by less than half an hour (relative
// timestamps wrap every hour; units of 3600 s / 2^31 in bits 1..31).
bool behind(uint32_t ts, uint32_t ref) noexcept {
  const uint32_t delta = ((ts >> 1) - (ref >> 1)) & 0x7FFFFFFFu;
  return delta > 0x40000000u;
}
uint64_t key(const EntityId& id) noexcept {
  return (static_cast<uint64_t>(id.site) << 32) | (static_cast<uint64_t>(id.application) << 16) | id.entity;
}
}  // namespace

EntityTable::EntityTable(size_t capacity, int64_t timeout_ns, const dynamics::NedOrigin& origin,
                         int64_t resync_ns, uint32_t resync_updates)
    : timeout_ns_(timeout_ns), resync_ns_(resync_ns), resync_updates_(resync_updates), origin_(origin) {
  if (capacity < 1 || capacity > kMaxCapacity) throw std::invalid_argument("entity table capacity out of range");
  entities_.resize(capacity);
  size_t slots = 1;
  while (slots < 2 * capacity) slots <<= 1;
  index_.assign(slots, kEmpty);
  mask_ = slots - 1;
}

size_t EntityTable::home(const EntityId& id) const noexcept { return static_cast<size_t>(mix(key(id))) & mask_; }

size_t EntityTable::slot_of(const EntityId& id) const noexcept {
  for (size_t s = home(id);; s = (s + 1) & mask_) {
    const uint32_t i = index_[s];
    if (i == kEmpty) return kNpos;
    if (entities_[i].id == id) return s;
  }
}

const RemoteEntity* EntityTable::find(const EntityId& id) const noexcept {
  const size_t s = slot_of(id);
  return s == kNpos ? nullptr : &entities_[index_[s]];
}

// Backward-shift deletion keeps linear-probing chains intact without tombstones.
void EntityTable::erase_slot(size_t hole) noexcept {
  index_[hole] = kEmpty;
  for (size_t s = (hole + 1) & mask_; index_[s] != kEmpty; s = (s + 1) & mask_) {
    const size_t h = home(entities_[index_[s]].id);
    // Move the entry back if its home is not in (hole, s] (cyclically).
    const bool in_range = hole <= s ? (h > hole && h <= s) : (h > hole || h <= s);
    if (!in_range) {
      index_[hole] = index_[s];
      index_[s] = kEmpty;
      hole = s;
    }
  }
}

void EntityTable::remove_at(size_t i) noexcept {
  erase_slot(slot_of(entities_[i].id));
  const size_t last = count_ - 1;
  if (i != last) {
    const size_t s = slot_of(entities_[last].id);
    entities_[i] = entities_[last];
    index_[s] = static_cast<uint32_t>(i);
  }
  --count_;
}

void EntityTable::dead_reckon_one(RemoteEntity& e, int64_t t_ns) const noexcept {
  const double t = static_cast<double>(t_ns - e.t_update_ns) * 1e-9;
  dead_reckon(e.dr, e.dr_cache, t, e.pos_ecef_m, e.r_ecef_from_body);
  e.pos_ned_m = origin_.ned_from_ecef(e.pos_ecef_m);
}

Status EntityTable::update(const EntityState& es, int64_t t_ns) noexcept {
  size_t s = slot_of(es.id);
  RemoteEntity* e;
  if (s == kNpos) {
    if (count_ >= entities_.size()) return Status::kFull;
    for (s = home(es.id); index_[s] != kEmpty; s = (s + 1) & mask_) {
    }
    index_[s] = static_cast<uint32_t>(count_);
    e = &entities_[count_++];
    *e = RemoteEntity{};
    ++inserted_;
  } else {
    e = &entities_[index_[s]];
    if (behind(es.header.timestamp, e->last_timestamp)) {
      // Out of order, or the start of another timeline (a restarted peer; or the last
      // accepted PDU was forged far ahead). Counted; taken after a bounded wait or once the
      // other timeline has shown resync_updates consistent PDUs.
      const bool chain = e->alt_count > 0 && !behind(es.header.timestamp, e->alt_timestamp);
      e->alt_count = chain ? e->alt_count + 1 : 1;
      e->alt_timestamp = es.header.timestamp;
      const bool waited = t_ns - e->t_update_ns >= resync_ns_;
      kernel::StateHasher h(digest_);
      h.u64(4);
      h.u64(key(es.id));
      h.i64(t_ns);
      h.u64(es.header.timestamp);
      h.u64(e->alt_count);
      digest_ = h.digest();
      if (!waited && e->alt_count < resync_updates_) {
        ++out_of_order_;
        return Status::kInvalid;
      }
      ++resynced_;
    }
    e->alt_count = 0;
  }
  e->id = es.id;
  e->type = es.type;
  e->force_id = es.force_id;
  e->exercise = es.header.exercise;
  e->marking = es.marking;
  e->appearance = es.appearance;
  e->capabilities = es.capabilities;
  e->last_timestamp = es.header.timestamp;
  e->t_update_ns = t_ns;
  ++e->updates;
  e->dr = dr_state_from(es);
  e->dr_cache = make_cache(e->dr);
  dead_reckon_one(*e, t_ns);

  kernel::StateHasher h(digest_);
  h.u64(1);
  h.u64(key(es.id));
  h.i64(t_ns);
  h.u64(es.header.timestamp);
  h.u64(es.dr.algorithm);
  h.f64(e->dr.p0_ecef_m.x());
  h.f64(e->dr.p0_ecef_m.y());
  h.f64(e->dr.p0_ecef_m.z());
  h.f64(e->dr.v0_mps.x());
  h.f64(e->dr.v0_mps.y());
  h.f64(e->dr.v0_mps.z());
  h.f64(e->dr.a0_mps2.x());
  h.f64(e->dr.a0_mps2.y());
  h.f64(e->dr.a0_mps2.z());
  h.f64(e->dr.w_body_rps.x());
  h.f64(e->dr.w_body_rps.y());
  h.f64(e->dr.w_body_rps.z());
  h.f64(static_cast<double>(es.orientation.psi));
  h.f64(static_cast<double>(es.orientation.theta));
  h.f64(static_cast<double>(es.orientation.phi));
  h.u64(es.appearance);
  digest_ = h.digest();
  return Status::kOk;
}

void EntityTable::step(int64_t t_ns) noexcept {
  size_t i = 0;
  while (i < count_) {
    RemoteEntity& e = entities_[i];
    if (t_ns - e.t_update_ns > timeout_ns_) {
      kernel::StateHasher h(digest_);
      h.u64(2);
      h.u64(key(e.id));
      h.i64(t_ns);
      digest_ = h.digest();
      ++timed_out_;
      remove_at(i);  // the last entity moves to i: look at i again
      continue;
    }
    dead_reckon_one(e, t_ns);
    ++i;
  }
}

void EntityTable::clear() noexcept {
  for (uint32_t& s : index_) s = kEmpty;
  count_ = 0;
  kernel::StateHasher h(digest_);
  h.u64(3);
  digest_ = h.digest();
}

void EntityTable::hash_state(kernel::StateHasher& h) const noexcept {
  h.u64(count_);
  h.u64(digest_);
}

}  // namespace keel::net::dis
