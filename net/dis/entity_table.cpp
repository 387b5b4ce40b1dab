// Remote entity table (see entity_table.hpp).
#include "net/dis/entity_table.hpp"

#include <algorithm>
#include <array>
#include <limits>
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
  t_upd_d_.assign(capacity, 0.0);
  dt_wide_.assign(capacity, 0.0);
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
  t_upd_d_[to] = t_upd_d_[from];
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
  t_upd_d_[i] = static_cast<double>(e.t_update_ns);
  oldest_upd_ns_ = std::min(oldest_upd_ns_, e.t_update_ns);
  wide_times_ = wide_times_ || e.t_update_ns >= kExactNs || e.t_update_ns <= -kExactNs;
  body_seen_ = body_seen_ || (a >= 6 && a <= 9);
  alg_[i] = a;
}

void EntityTable::dead_reckon_one(size_t i, int64_t t_ns) noexcept {
  const RemoteEntity& e = entities_[i];
  const double t = static_cast<double>(t_ns - e.t_update_ns) * 1e-9;
  const Vec3 pos = dead_reckon_position(e.dr, e.dr_cache, t);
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

namespace {

// EntityTable::step's loop: t = (td - tu) 1e-9, P = (P0 + t V) + (t^2/2) A, then NED = R (P - O), the same
// operations in the same order as dead_reckon() and NedOrigin::ned_from_ecef() (so the same
// bits: the bit-identity test pins it), over plain arrays of doubles. The arrays are
// restrict parameters (GCC proves independence from those, not from restrict copies of
// members) and the rotation and origin are values: nothing is reloaded per entity and the
// loop vectorises. -O2's vectoriser ("very cheap" cost model) refuses a loop whose trip
// count may leave a remainder; this one is element-wise IEEE arithmetic (the same bits per
// lane; no fused multiply-add on the baseline x86-64 target), so it gets the dynamic model.
// GCC only: clang has no optimize attribute (and -Werror refuses an unknown one); its own
// vectoriser takes this loop at -O2.
#if defined(__GNUC__) && !defined(__clang__)
#define KEEL_VECTORISE __attribute__((optimize("tree-vectorize", "vect-cost-model=dynamic")))
#else
#define KEEL_VECTORISE
#endif
KEEL_VECTORISE void world_axes_pass(
    size_t n, double td, const double* __restrict tu, const double* __restrict p0x, const double* __restrict p0y,
    const double* __restrict p0z, const double* __restrict vx, const double* __restrict vy,
    const double* __restrict vz, const double* __restrict ax, const double* __restrict ay,
    const double* __restrict az, double* __restrict px, double* __restrict py, double* __restrict pz,
    double* __restrict nx, double* __restrict ny, double* __restrict nz, const std::array<double, 9> r, double ox,
    double oy, double oz) noexcept {
  const double r00 = r[0], r01 = r[1], r02 = r[2], r10 = r[3], r11 = r[4], r12 = r[5];
  const double r20 = r[6], r21 = r[7], r22 = r[8];
  for (size_t k = 0; k < n; ++k) {
    const double t = (td - tu[k]) * 1e-9;
    const double hh = 0.5 * t * t;
    const double x = p0x[k] + t * vx[k] + hh * ax[k];
    const double y = p0y[k] + t * vy[k] + hh * ay[k];
    const double z = p0z[k] + t * vz[k] + hh * az[k];
    px[k] = x;
    py[k] = y;
    pz[k] = z;
    // Eigen's order of the 3x3 product: rows 0 and 1 as one packet, (r0 dx + r1 dy) + r2 dz;
    // row 2 a scalar redux that splits in halves, r0 dx + (r1 dy + r2 dz).
    const double dx = x - ox, dy = y - oy, dz = z - oz;
    nx[k] = r00 * dx + r01 * dy + r02 * dz;
    ny[k] = r10 * dx + r11 * dy + r12 * dz;
    nz[k] = r20 * dx + (r21 * dy + r22 * dz);
  }
}

}  // namespace

void EntityTable::step(int64_t t_ns) noexcept {
  step_ns_ = t_ns;
  ++steps_;
  // Timeouts, in index order, only when one is possible: oldest_upd_ns_ is a lower bound of
  // every update time (an update only makes an entity younger), made exact by each scan.
  if (count_ > 0 && t_ns - oldest_upd_ns_ > timeout_ns_) {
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
    oldest_upd_ns_ = std::numeric_limits<int64_t>::max();
    for (size_t k = 0; k < count_; ++k) oldest_upd_ns_ = std::min(oldest_upd_ns_, t_upd_[k]);
  }
  const size_t n = count_;
  // t = double(t_ns - t_update) * 1e-9 per entity. With every time below 2^53 ns (104 days)
  // double(t_ns) - double(t_update) is that same double exactly (integers below 2^53 are
  // exact, and so is their difference), and needs no integer conversion per entity, so it
  // vectorises. Beyond that (never in practice), the exact conversion into a scratch array
  // as minus the difference: 0 - (-d) is d, bit for bit.
  const double* tu = t_upd_d_.data();
  double td = static_cast<double>(t_ns);
  if (wide_times_ || t_ns >= kExactNs || t_ns <= -kExactNs) {
    for (size_t k = 0; k < n; ++k) dt_wide_[k] = -static_cast<double>(t_ns - t_upd_[k]);
    tu = dt_wide_.data();
    td = 0.0;
  }
  const Mat3& rm = origin_.r_ned_from_ecef();
  world_axes_pass(n, td, tu, p0x_.data(), p0y_.data(), p0z_.data(), vx_.data(), vy_.data(), vz_.data(), ax_.data(),
                  ay_.data(), az_.data(), px_.data(), py_.data(), pz_.data(), nx_.data(), ny_.data(), nz_.data(),
                  {rm(0, 0), rm(0, 1), rm(0, 2), rm(1, 0), rm(1, 1), rm(1, 2), rm(2, 0), rm(2, 1), rm(2, 2)},
                  origin_.origin_ecef_m().x(), origin_.origin_ecef_m().y(), origin_.origin_ecef_m().z());
  // Body-axes algorithms (6-9), when there may be any (body_seen_: one was taken in since a
  // pass last found none): the full formulas over what the loop above gave them (the
  // position only: the attitude is computed when asked for).
  if (!body_seen_) return;
  size_t body = 0;
  const uint8_t* alg = alg_.data();
  for (size_t k = 0; k < n; ++k) {
    if (alg[k] >= 6 && alg[k] <= 9) {
      dead_reckon_one(k, t_ns);
      ++body;
    }
  }
  body_seen_ = body > 0;
}

void EntityTable::clear() noexcept {
  for (uint32_t& s : index_) s = kEmpty;
  count_ = 0;
  oldest_upd_ns_ = std::numeric_limits<int64_t>::max();
  kernel::StateHasher h(digest_);
  h.u64(3);
  digest_ = h.digest();
}

void EntityTable::hash_state(kernel::StateHasher& h) const noexcept {
  h.u64(count_);
  h.u64(digest_);
}

}  // namespace keel::net::dis
