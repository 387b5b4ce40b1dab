// Remote entity table (see entity_table.hpp).
#include "net/dis/entity_table.hpp"

#include <algorithm>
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
  for (auto* v : {&p0x_, &p0y_, &p0z_, &vx_, &vy_, &vz_, &ax_, &ay_, &az_, &px_, &py_, &pz_, &nx_, &ny_, &nz_}) {
    v->assign(capacity, 0.0);
  }
  t_upd_.assign(capacity, 0);
  alg_.assign(capacity, 0);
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
    move_hot(i, last);
    index_[s] = static_cast<uint32_t>(i);
  }
  --count_;
}

void EntityTable::move_hot(size_t to, size_t from) noexcept {
  for (auto* v : {&p0x_, &p0y_, &p0z_, &vx_, &vy_, &vz_, &ax_, &ay_, &az_, &px_, &py_, &pz_, &nx_, &ny_, &nz_}) {
    (*v)[to] = (*v)[from];
  }
  t_upd_[to] = t_upd_[from];
  alg_[to] = alg_[from];
}

// The world-axes terms of algorithms 0-5 as the SoA loop uses them: P = P0 + V t + A t^2/2
// with V = A = 0 where the algorithm has none (static, 0, unknown: held at P0), A = 0 for 2-3.
void EntityTable::set_hot(size_t i) noexcept {
  const RemoteEntity& e = entities_[i];
  const uint8_t a = e.dr.algorithm;
  const bool moves = a >= 2 && a <= 5, accel = a == 4 || a == 5;
  p0x_[i] = e.dr.p0_ecef_m.x();
  p0y_[i] = e.dr.p0_ecef_m.y();
  p0z_[i] = e.dr.p0_ecef_m.z();
  vx_[i] = moves ? e.dr_cache.v.x() : 0.0;
  vy_[i] = moves ? e.dr_cache.v.y() : 0.0;
  vz_[i] = moves ? e.dr_cache.v.z() : 0.0;
  ax_[i] = accel ? e.dr_cache.a.x() : 0.0;
  ay_[i] = accel ? e.dr_cache.a.y() : 0.0;
  az_[i] = accel ? e.dr_cache.a.z() : 0.0;
  t_upd_[i] = e.t_update_ns;
  alg_[i] = a;
}

void EntityTable::dead_reckon_one(size_t i, int64_t t_ns) noexcept {
  const RemoteEntity& e = entities_[i];
  const double t = static_cast<double>(t_ns - e.t_update_ns) * 1e-9;
  Vec3 pos;
  Mat3 r;
  dead_reckon(e.dr, e.dr_cache, t, pos, r);
  const Vec3 ned = origin_.ned_from_ecef(pos);
  px_[i] = pos.x();
  py_[i] = pos.y();
  pz_[i] = pos.z();
  nx_[i] = ned.x();
  ny_[i] = ned.y();
  nz_[i] = ned.z();
}

double EntityTable::dr_elapsed_s(size_t i) const noexcept {
  const RemoteEntity& e = entities_[i];
  const int64_t at = e.steps_at_update == steps_ ? e.t_update_ns : step_ns_;
  return static_cast<double>(at - e.t_update_ns) * 1e-9;
}

Mat3 EntityTable::r_ecef_from_body(size_t i) const noexcept {
  const RemoteEntity& e = entities_[i];
  return dead_reckon_orientation(e.dr.algorithm, e.dr.r0_ecef_from_body, e.dr_cache.r0_w, e.dr_cache.r0_w2,
                                 e.dr_cache.w_norm, dr_elapsed_s(i));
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
  e->steps_at_update = steps_;
  const auto i = static_cast<size_t>(e - entities_.data());
  set_hot(i);
  dead_reckon_one(i, t_ns);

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
  step_ns_ = t_ns;
  ++steps_;
  // Timeouts first (over the update times alone), in index order as before.
  size_t i = 0;
  while (i < count_) {
    if (t_ns - t_upd_[i] > timeout_ns_) {
      kernel::StateHasher h(digest_);
      h.u64(2);
      h.u64(key(entities_[i].id));
      h.i64(t_ns);
      digest_ = h.digest();
      ++timed_out_;
      remove_at(i);  // the last entity moves to i: look at i again
      continue;
    }
    ++i;
  }
  const size_t n = count_;
  const int64_t* tu = t_upd_.data();
  // P = (P0 + t V) + (t^2/2) A, then NED = R (P - O): the same operations, in the same order,
  // as dead_reckon() and NedOrigin::ned_from_ecef() (so the same bits), over plain arrays.
  const double *p0x = p0x_.data(), *p0y = p0y_.data(), *p0z = p0z_.data();
  const double *vx = vx_.data(), *vy = vy_.data(), *vz = vz_.data();
  const double *ax = ax_.data(), *ay = ay_.data(), *az = az_.data();
  double *px = px_.data(), *py = py_.data(), *pz = pz_.data();
  double *nx = nx_.data(), *ny = ny_.data(), *nz = nz_.data();
  for (size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(t_ns - tu[k]) * 1e-9;
    const double hh = 0.5 * t * t;
    const double x = p0x[k] + t * vx[k] + hh * ax[k];
    const double y = p0y[k] + t * vy[k] + hh * ay[k];
    const double z = p0z[k] + t * vz[k] + hh * az[k];
    px[k] = x;
    py[k] = y;
    pz[k] = z;
    const Vec3 ned = origin_.ned_from_ecef(Vec3(x, y, z));  // Eigen's own order of the 3x3 product
    nx[k] = ned.x();
    ny[k] = ned.y();
    nz[k] = ned.z();
  }
  // Body-axes algorithms (6-9): the full formulas over what the loop above gave them.
  const uint8_t* alg = alg_.data();
  for (size_t k = 0; k < n; ++k) {
    if (alg[k] >= 6 && alg[k] <= 9) dead_reckon_one(k, t_ns);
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
