// The DIS component in a real kernel on the simulated clock: remote entities, echoes and
// exercises, refusals by reason, Stop/Freeze and Start/Resume with Acknowledge, heartbeat
// and thresholds, two simulators dead-reckoning each other in lockstep, and no allocation.
#include <atomic>
#include <cmath>
#include <deque>
#include <memory>
#include <numbers>
#include <vector>

#include "app/scripted_ownship.hpp"
#include "kernel/clock.hpp"
#include "kernel/kernel.hpp"
#include "kernel/weapons/weapons.hpp"
#include "net/dis/dis_component.hpp"
#include "net/dis/dis_weapons.hpp"

#include <CppUTest/TestHarness.h>

using namespace keel;
using namespace keel::net::dis;
using Bytes = std::vector<uint8_t>;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const dynamics::NedOrigin kOrigin(36.9 * kDeg, -75.0 * kDeg);

// Datagrams queued by the test, delivered at their tick (fixed capacity after set-up).
class QueueSource final : public kernel::InputSource {
 public:
  void add(uint64_t tick, Bytes b) { q_.push_back({tick, std::move(b)}); }
  void poll(uint64_t tick, int64_t, kernel::InputBatch& batch) noexcept override {
    while (next_ < q_.size() && q_[next_].first <= tick) {
      (void)batch.push(kernel::InputKind::kDisPdu, 0, 0, q_[next_].second);
      ++next_;
    }
  }

 private:
  std::vector<std::pair<uint64_t, Bytes>> q_;
  size_t next_ = 0;
};

// A sink that keeps the last kKeep datagrams in fixed storage (no allocation per send).
class RecordingSink final : public DatagramSink {
 public:
  static constexpr size_t kKeep = 64;
  bool send(std::span<const uint8_t> d) noexcept override {
    Slot& s = slots_[count_ % kKeep];
    s.size = d.size();
    std::copy(d.begin(), d.end(), s.bytes.begin());
    ++count_;
    return true;
  }
  [[nodiscard]] size_t count() const { return count_; }
  [[nodiscard]] std::span<const uint8_t> get(size_t i) const {  // i-th datagram ever sent
    const Slot& s = slots_[i % kKeep];
    return {s.bytes.data(), s.size};
  }
  // Number of datagrams of `type` among the kept ones.
  [[nodiscard]] size_t of_type(uint8_t type) const {
    size_t n = 0;
    for (size_t i = count_ > kKeep ? count_ - kKeep : 0; i < count_; ++i) n += get(i)[2] == type;
    return n;
  }

 private:
  struct Slot {
    size_t size = 0;
    std::array<uint8_t, kMaxPduBytes> bytes{};
  };
  std::array<Slot, kKeep> slots_{};
  size_t count_ = 0;
};

DisConfig config(uint16_t entity) {
  DisConfig c;
  c.exercise = 5;
  c.id = {7, 11, entity};
  c.marking = "SHIP" + std::to_string(entity);
  // The simulation manager the siman tests send from (issue 15 item 10: opt-in).
  c.siman_manager_set = true;
  c.siman_site = 50;
  c.siman_application = 60;
  return c;
}

app::ScriptedOwnShipConfig straight(double heading_deg, double north) {
  app::ScriptedOwnShipConfig s;
  s.enabled = true;
  s.north_m = north;
  s.depth_m = 40;
  s.heading_rad = heading_deg * kDeg;
  s.legs = {{1000, 4.0, 0.0}};
  return s;
}

struct Sim {
  kernel::SimClock clock;
  kernel::Kernel k;
  kernel::OwnShip own;
  QueueSource source;
  RecordingSink sink;
  std::unique_ptr<app::ScriptedOwnShip> track;
  std::unique_ptr<DisComponent> dis;
  Sim(const DisConfig& c, const app::ScriptedOwnShipConfig& s, uint64_t max_ticks = 0)
      : k(kernel::KernelConfig{50.0, 3, max_ticks, false}, clock) {
    track = std::make_unique<app::ScriptedOwnShip>(s, kOrigin, own);
    dis = std::make_unique<DisComponent>(c, own, kOrigin, k.rejections(), &sink);
    k.add_source(&source);
    k.add_component(track.get());
    k.add_component(dis.get());
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) k.run_one_tick();
  }
};

Bytes es_from(uint8_t exercise, EntityId id, const dynamics::Vec3& ned, int64_t t_ns = 0) {
  EntityState p;
  p.header.exercise = exercise;
  p.header.timestamp = timestamp_from_ns(t_ns, false);
  p.id = id;
  p.type = {1, 3, 225, 1, 0, 0, 0};
  const dynamics::Vec3 e = kOrigin.ecef_from_ned(ned);
  p.location_m = {e.x(), e.y(), e.z()};
  p.dr.algorithm = 1;
  p.marking.set("CONTACT");
  std::array<uint8_t, 256> b{};
  const size_t n = encode(p, b);
  return Bytes(b.begin(), b.begin() + static_cast<long>(n));
}

template <typename P>
Bytes bytes_of(const P& p) {
  std::array<uint8_t, 256> b{};
  const size_t n = encode(p, b);
  return Bytes(b.begin(), b.begin() + static_cast<long>(n));
}

}  // namespace

TEST_GROUP(DisComponent){};

TEST(DisComponent, RemoteEntityStateFillsTheContactList) {
  Sim s(config(1), straight(0, 0));
  s.source.add(0, es_from(5, {9, 9, 100}, {1000, 200, 0}));
  s.ticks(2);
  const EntityTable& t = s.dis->remote_entities();
  LONGS_EQUAL(1, t.size());
  const RemoteEntity* e = t.find({9, 9, 100});
  CHECK(e != nullptr);
  STRCMP_EQUAL("CONTACT", std::string(e->marking.view()).c_str());
  DOUBLES_EQUAL(1000.0, t.pos_ned(*e).x(), 1e-6);
  DOUBLES_EQUAL(200.0, t.pos_ned(*e).y(), 1e-6);
}

TEST(DisComponent, OwnEchoesAndOtherExercisesAreIgnoredAndCounted) {
  Sim s(config(1), straight(0, 0));
  s.source.add(0, es_from(5, {7, 11, 1}, {0, 0, 0}));    // our own id
  s.source.add(0, es_from(6, {9, 9, 100}, {0, 0, 0}));   // another exercise
  s.ticks(2);
  LONGS_EQUAL(0, s.dis->remote_entities().size());
  LONGS_EQUAL(1, s.dis->stats().own_echoes);
  LONGS_EQUAL(1, s.dis->stats().other_exercise);
  LONGS_EQUAL(0, s.k.rejections().total());
}

TEST(DisComponent, MalformedPdusAreRefusedByReasonAndChangeNothingElse) {
  Sim s(config(1), straight(0, 0));
  Bytes good = es_from(5, {9, 9, 100}, {10, 10, 0});
  Bytes truncated = good;
  truncated.resize(60);
  Bytes trailing = good;
  trailing.push_back(0);
  Bytes overrun = good;
  overrun[19] = 4;
  Bytes version = good;
  version[0] = 9;
  Bytes signal = good;
  signal[2] = 26;
  for (uint64_t tick : {1ull, 2ull, 3ull}) {
    for (const Bytes* b : {&truncated, &trailing, &overrun, &version, &signal}) s.source.add(tick, *b);
  }
  s.source.add(4, good);
  s.ticks(6);
  LONGS_EQUAL(3, s.k.rejections().count_of("dis.truncated"));
  LONGS_EQUAL(3, s.k.rejections().count_of("dis.length_mismatch"));
  LONGS_EQUAL(3, s.k.rejections().count_of("dis.count_overrun"));
  LONGS_EQUAL(3, s.k.rejections().count_of("dis.unknown_version"));
  LONGS_EQUAL(3, s.dis->stats().skipped_by_type[26]);
  LONGS_EQUAL(1, s.dis->remote_entities().size());  // the good one, after the flood
  LONGS_EQUAL(1, s.dis->stats().es_sent);           // own ship: just its first PDU
}

TEST(DisComponent, StopFreezeFreezesTheKernelAndIsAcknowledged) {
  Sim s(config(1), straight(0, 0));
  StopFreeze f;
  f.header.exercise = 5;
  f.originating = {50, 60, 0};
  f.receiving = {kAllSites, kAllApplications, 0};
  f.frozen_behavior = 0x02 | 0x04;
  f.request_id = 901;
  s.source.add(5, bytes_of(f));
  StartResume r;
  r.header.exercise = 5;
  r.originating = {50, 60, 0};
  r.receiving = {7, 11, 0};
  r.request_id = 902;
  s.source.add(300, bytes_of(r));
  s.ticks(5);
  CHECK(!s.k.frozen());
  s.ticks(2);
  CHECK(s.k.frozen());
  const int64_t frozen_at = s.k.sim_time_ns();
  // The Acknowledge: Stop/Freeze, able to comply, request id echoed, to the originator.
  bool acked = false;
  for (size_t i = 0; i < s.sink.count(); ++i) {
    if (s.sink.get(i)[2] != static_cast<uint8_t>(PduType::kAcknowledge)) continue;
    Acknowledge a;
    CHECK(decode(s.sink.get(i), a) == Error::kOk);
    LONGS_EQUAL(4, a.ack_flag);
    LONGS_EQUAL(1, a.response_flag);
    LONGS_EQUAL(901, a.request_id);
    CHECK(a.receiving == (EntityId{50, 60, 0}));
    acked = true;
  }
  CHECK(acked);
  s.ticks(250);  // 5 s frozen: simulated time stands still, the heartbeat goes on (bit 1)
  LONGS_EQUAL(frozen_at, s.k.sim_time_ns());
  CHECK(s.dis->own_entity().sent_count(SendReason::kHeartbeat) + s.dis->own_entity().sent_count(SendReason::kAppearance) >= 1);
  EntityState last;
  for (size_t i = s.sink.count(); i-- > 0;) {
    if (s.sink.get(i)[2] == 1) {
      CHECK(decode(s.sink.get(i), last) == Error::kOk);
      break;
    }
  }
  CHECK((last.appearance & kAppearanceFrozen) != 0);
  s.ticks(50);
  CHECK(!s.k.frozen());
  CHECK(s.k.sim_time_ns() > frozen_at);
  LONGS_EQUAL(1, s.dis->stats().freezes);
  LONGS_EQUAL(1, s.dis->stats().resumes);
  LONGS_EQUAL(2, s.dis->stats().acks_sent);
}

TEST(DisComponent, FreezeAddressedToAnotherSimulationIsIgnored) {
  Sim s(config(1), straight(0, 0));
  StopFreeze f;
  f.header.exercise = 5;
  f.receiving = {8, 11, 0};  // another site
  s.source.add(0, bytes_of(f));
  s.ticks(3);
  CHECK(!s.k.frozen());
  LONGS_EQUAL(1, s.dis->stats().siman_not_addressed);
  LONGS_EQUAL(0, s.sink.of_type(static_cast<uint8_t>(PduType::kAcknowledge)));
}

TEST(DisComponent, FrozenWithoutTransmitUpdatesSendsNothing) {
  Sim s(config(1), straight(0, 0));
  StopFreeze f;
  f.header.exercise = 5;
  f.originating = {50, 60, 0};
  f.receiving = {kAllSites, kAllApplications, kAllEntities};
  f.frozen_behavior = 0;
  s.source.add(1, bytes_of(f));
  s.ticks(3);
  CHECK(s.k.frozen());
  const uint64_t es = s.dis->stats().es_sent;
  s.ticks(600);
  LONGS_EQUAL(es, s.dis->stats().es_sent);
}

TEST(DisComponent, SteadyOwnShipSendsOnTheHeartbeat) {
  Sim s(config(1), straight(45, 0));
  s.ticks(50 * 16);  // 16 s
  const OwnEntity& o = s.dis->own_entity();
  LONGS_EQUAL(1, o.sent_count(SendReason::kFirst));
  LONGS_EQUAL(3, o.sent_count(SendReason::kHeartbeat));  // 5, 10, 15 s
  LONGS_EQUAL(0, o.sent_count(SendReason::kPosition) + o.sent_count(SendReason::kOrientation));
  CHECK(o.position_error_m() < 1e-3);
}

// Two simulators in lockstep, each feeding the other's kernel its PDUs: each dead-reckons
// the other within 1 m of the other's true position at every tick between updates.
TEST(DisComponent, TwoShipsDeadReckonEachOtherWithinTheThreshold) {
  app::ScriptedOwnShipConfig za = straight(0, 0);
  za.legs = {{10, 5.0, 0}, {3, 5.0, 5 * kDeg}, {3, 6.0, -5 * kDeg}, {6, 6.0, 2 * kDeg}};
  app::ScriptedOwnShipConfig zb = straight(90, 500);
  zb.legs = {{7, 3.0, 0}, {4, 3.5, -3 * kDeg}, {5, 4.0, 0}};
  for (uint8_t algo : {uint8_t{4}, uint8_t{2}, uint8_t{8}}) {
    DisConfig ca = config(1), cb = config(2);
    ca.dr_algorithm = cb.dr_algorithm = algo;
    Sim a(ca, za), b(cb, zb);
    size_t fed_a = 0, fed_b = 0;
    double worst_ab = 0, worst_ba = 0;
    for (int tick = 0; tick < 50 * 40; ++tick) {
      a.ticks(1);
      b.ticks(1);
      // Deliver what each sent this tick to the other's next tick (20 ms latency).
      for (; fed_a < a.sink.count(); ++fed_a) {
        auto d = a.sink.get(fed_a);
        b.source.add(static_cast<uint64_t>(tick + 1), Bytes(d.begin(), d.end()));
      }
      for (; fed_b < b.sink.count(); ++fed_b) {
        auto d = b.sink.get(fed_b);
        a.source.add(static_cast<uint64_t>(tick + 1), Bytes(d.begin(), d.end()));
      }
      if (const RemoteEntity* e = b.dis->remote_entities().find({7, 11, 1})) {
        const dynamics::Vec3 truth(a.own.pos_ecef_m[0], a.own.pos_ecef_m[1], a.own.pos_ecef_m[2]);
        worst_ab = std::fmax(worst_ab, (b.dis->remote_entities().pos_ecef(*e) - truth).norm());
      }
      if (const RemoteEntity* e = a.dis->remote_entities().find({7, 11, 2})) {
        const dynamics::Vec3 truth(b.own.pos_ecef_m[0], b.own.pos_ecef_m[1], b.own.pos_ecef_m[2]);
        worst_ba = std::fmax(worst_ba, (a.dis->remote_entities().pos_ecef(*e) - truth).norm());
      }
    }
    LONGS_EQUAL(1, a.dis->remote_entities().size());
    LONGS_EQUAL(1, b.dis->remote_entities().size());
    // Threshold 1 m plus one tick of latency at <= 6 m/s (the receiver is 20 ms behind).
    if (worst_ab > 1.0 + 6.0 * 0.02 || worst_ba > 1.0 + 6.0 * 0.02) {
      char msg[128];
      std::snprintf(msg, sizeof msg, "DRM %d: worst DR error A in B %.3f m, B in A %.3f m", algo, worst_ab, worst_ba);
      FAIL(msg);
    }
  }
}

TEST(DisComponent, FireAndDetonationCarryTheEventId) {
  Sim s(config(1), straight(0, 0));
  s.ticks(1);
  kernel::TickContext ctx;
  FireRequest f;
  f.target = {9, 9, 100};
  f.descriptor = {{2, 7, 225, 1, 10, 1, 0}, 1000, 1000, 1, 0};
  f.range_m = 5000;
  const EventId ev = s.dis->send_fire(f, ctx);
  DetonationRequest d;
  d.event = ev;
  d.target = f.target;
  d.descriptor = f.descriptor;
  d.result = DetonationResult::kEntityImpact;
  s.dis->send_detonation(d, ctx);
  Fire fd;
  Detonation dd;
  CHECK(decode(s.sink.get(s.sink.count() - 2), fd) == Error::kOk);
  CHECK(decode(s.sink.get(s.sink.count() - 1), dd) == Error::kOk);
  CHECK(fd.event == ev);
  CHECK(dd.event == ev);
  CHECK(fd.firing == (EntityId{7, 11, 1}));
  LONGS_EQUAL(1, dd.result);
  CHECK(s.dis->send_fire(f, ctx).event == ev.event + 1);
}

TEST(DisComponent, TenThousandTicksWithTrafficAllocateNothing) {
  DisConfig c = config(1);
  Sim s(c, straight(0, 0), 10'000);
  // 200 remote entities refreshed every second, malformed PDUs and SIMAN mixed in.
  for (uint64_t tick = 0; tick < 10'000; tick += 50) {
    for (uint16_t i = 0; i < 200; ++i) {
      s.source.add(tick, es_from(5, {9, 9, static_cast<uint16_t>(100 + i)}, {10.0 * i, 0, 0},
                                 static_cast<int64_t>(tick) * 20'000'000));
    }
    Bytes bad = es_from(5, {9, 9, 1}, {0, 0, 0});
    bad.resize(77);
    s.source.add(tick, bad);
  }
  s.k.freeze();
  std::atomic<bool> stop{false};
  s.k.run(stop);
  LONGS_EQUAL(10'000, s.k.ticks());
  LONGS_EQUAL(200, s.dis->remote_entities().size());
  LONGS_EQUAL(200, s.k.rejections().count_of("dis.truncated"));
  UNSIGNED_LONGLONGS_EQUAL(0, s.k.allocs_after_freeze().allocs);
  UNSIGNED_LONGLONGS_EQUAL(0, s.k.allocs_after_freeze().frees);
}

// ---- issue 15 hardening -------------------------------------------------------------------

namespace {
Bytes stop_freeze_from(EntityId from, uint8_t behaviour, uint32_t request) {
  StopFreeze f;
  f.header.exercise = 5;
  f.originating = from;
  f.receiving = {kAllSites, kAllApplications, 0};
  f.frozen_behavior = behaviour;
  f.request_id = request;
  return bytes_of(f);
}
Bytes start_resume_from(EntityId from, uint32_t request) {
  StartResume r;
  r.header.exercise = 5;
  r.originating = from;
  r.receiving = {kAllSites, kAllApplications, 0};
  r.request_id = request;
  return bytes_of(r);
}
// The last Entity State the sink saw at or after datagram index `from`; false if none.
bool first_es_after(const RecordingSink& sink, size_t from, EntityState& out) {
  for (size_t i = from; i < sink.count(); ++i) {
    if (sink.get(i)[2] == 1) return decode(sink.get(i), out) == Error::kOk;
  }
  return false;
}
}  // namespace

// Item 10: Stop/Freeze from anyone but the configured simulation manager is refused and
// counted, without an Acknowledge; with no manager configured nobody can freeze Keel.
TEST(DisComponent, SimulationManagementOnlyFromTheConfiguredManager) {
  Sim s(config(1), straight(0, 0));
  s.source.add(1, stop_freeze_from({51, 60, 0}, 0x06, 1));  // another site
  s.source.add(2, stop_freeze_from({50, 61, 0}, 0x06, 2));  // another application
  s.ticks(10);
  CHECK(!s.k.frozen());
  LONGS_EQUAL(2, s.k.rejections().count_of("dis.siman_refused"));
  LONGS_EQUAL(2, s.dis->stats().siman_refused);
  LONGS_EQUAL(0, s.sink.of_type(static_cast<uint8_t>(PduType::kAcknowledge)));
  s.source.add(10, stop_freeze_from({50, 60, 0}, 0x06, 3));  // the manager
  s.ticks(3);
  CHECK(s.k.frozen());
}

TEST(DisComponent, SimulationManagementRefusedWithNoManagerConfigured) {
  DisConfig unset = config(1);
  unset.siman_manager_set = false;
  Sim u(unset, straight(0, 0));
  u.source.add(1, stop_freeze_from({50, 60, 0}, 0x06, 4));
  u.ticks(5);
  CHECK(!u.k.frozen());
  LONGS_EQUAL(1, u.k.rejections().count_of("dis.siman_refused"));
}

TEST(DisComponent, SimulationManagerApplication65535MeansAnyApplication) {
  DisConfig any_app = config(1);
  any_app.siman_application = kAllApplications;  // any application of site 50
  Sim a(any_app, straight(0, 0));
  a.source.add(1, stop_freeze_from({50, 999, 0}, 0x06, 5));
  a.ticks(4);
  CHECK(a.k.frozen());
}

// Item 18: frozen with behaviour 0 (send nothing), then resumed: the first Entity State
// after the resume carries no frozen bit (the resume tick itself is still frozen).
TEST(DisComponent, FirstEntityStateAfterResumeIsNotMarkedFrozen) {
  Sim s(config(1), straight(0, 0));
  s.source.add(5, stop_freeze_from({50, 60, 0}, 0, 1));
  s.source.add(200, start_resume_from({50, 60, 0}, 2));
  s.ticks(199);
  CHECK(s.k.frozen());
  const size_t before = s.sink.count();
  s.ticks(100);
  CHECK(!s.k.frozen());
  EntityState es;
  CHECK(first_es_after(s.sink, before, es));
  LONGS_EQUAL(0, es.appearance & kAppearanceFrozen);
  // And no Entity State of the whole run carried the bit (behaviour 0 sends nothing frozen).
  for (size_t i = 0; i < s.sink.count(); ++i) {
    if (s.sink.get(i)[2] != 1) continue;
    CHECK(decode(s.sink.get(i), es) == Error::kOk);
    LONGS_EQUAL(0, es.appearance & kAppearanceFrozen);
  }
}

// Item 8: finite but unphysical values are refused by field (dis.out_of_bounds); a
// plausible PDU of the same entity is still taken.
TEST(DisComponent, EntityStateOutsidePhysicalBoundsIsRefusedNamingTheField) {
  Sim s(config(1), straight(0, 0));
  auto es_with = [](auto mutate) {
    EntityState p;
    p.header.exercise = 5;
    p.id = {9, 9, 100};
    const dynamics::Vec3 e = kOrigin.ecef_from_ned({10, 10, 0});
    p.location_m = {e.x(), e.y(), e.z()};
    p.dr.algorithm = 4;
    mutate(p);
    return bytes_of(p);
  };
  s.source.add(1, es_with([](EntityState& p) { p.location_m = {1e308, 0, 0}; }));
  s.source.add(1, es_with([](EntityState& p) { p.location_m.z = 7.1e6; }));  // ~1.4 R from centre
  s.source.add(1, es_with([](EntityState& p) { p.velocity_mps = {3001.0f, 0, 0}; }));
  s.source.add(1, es_with([](EntityState& p) { p.dr.accel_mps2 = {0, 0, 1e30f}; }));
  s.source.add(1, es_with([](EntityState& p) { p.dr.ang_vel_rps = {0, 1e9f, 0}; }));
  s.source.add(1, es_with([](EntityState& p) { p.orientation.psi = 1e20f; }));
  Fire f;
  f.header.exercise = 5;
  f.location_m = {0, 0, 1e300};
  s.source.add(1, bytes_of(f));
  s.source.add(2, es_with([](EntityState& p) { p.velocity_mps = {2999.0f, 0, 0}; }));
  s.ticks(4);
  LONGS_EQUAL(7, s.k.rejections().count_of("dis.out_of_bounds"));
  LONGS_EQUAL(1, s.dis->remote_entities().size());
  LONGS_EQUAL(1, s.dis->remote_entities()[0].updates);
  LONGS_EQUAL(0, s.dis->stats().fire_received);
  // The events name the field.
  std::vector<std::string> details;
  kernel::Event ev;
  while (s.k.rejections().next_event(ev)) details.emplace_back(ev.detail.data());
  LONGS_EQUAL(7, details.size());
  STRCMP_EQUAL("ES location: beyond 1.1 Earth radii", details[0].c_str());
  STRCMP_EQUAL("ES location: beyond 1.1 Earth radii", details[1].c_str());
  STRCMP_EQUAL("ES linear velocity: faster than 3 km/s", details[2].c_str());
  STRCMP_EQUAL("ES DR linear acceleration: over 1000 m/s2", details[3].c_str());
  STRCMP_EQUAL("ES DR angular velocity: over 100 rad/s", details[4].c_str());
  STRCMP_EQUAL("ES orientation: an angle beyond 2 pi rad", details[5].c_str());
  STRCMP_EQUAL("Fire location: beyond 1.1 Earth radii", details[6].c_str());
}

// Item 9: one Entity State with a timestamp far ahead must not lock the entity. The
// genuine timeline (behind it) is taken back after resync_updates consistent PDUs, or after
// resync_s without an accepted update; a peer that restarts (timestamps jump back) too.
TEST(DisComponent, OnePduFarAheadDoesNotLockAnEntity) {
  Sim s(config(1), straight(0, 0));
  const EntityId id{9, 9, 100};
  const int64_t kMin = 60'000'000'000;
  s.source.add(1, es_from(5, id, {0, 0, 0}, 1'000'000'000));
  s.source.add(2, es_from(5, id, {999, 999, 0}, 25 * kMin));  // forged: 25 minutes ahead
  // Genuine updates every tick (20 ms) after it, at 1 s + 20 ms k.
  for (int k = 1; k <= 5; ++k) {
    s.source.add(static_cast<uint64_t>(2 + k), es_from(5, id, {double(k), 0, 0}, 1'000'000'000 + k * 20'000'000));
  }
  s.ticks(4);  // ticks 0..3: the forged PDU (tick 2) and one genuine (tick 3) refused
  const RemoteEntity* e = s.dis->remote_entities().find(id);
  CHECK(e != nullptr);
  DOUBLES_EQUAL(999.0, s.dis->remote_entities().pos_ned(*e).x(), 1e-3);
  s.ticks(2);  // ticks 4, 5: the 3rd consistent genuine PDU retakes the entity
  e = s.dis->remote_entities().find(id);
  DOUBLES_EQUAL(3.0, s.dis->remote_entities().pos_ned(*e).x(), 1e-3);
  s.ticks(3);
  e = s.dis->remote_entities().find(id);
  DOUBLES_EQUAL(5.0, s.dis->remote_entities().pos_ned(*e).x(), 1e-3);
  LONGS_EQUAL(2, s.dis->stats().out_of_order);
  LONGS_EQUAL(1, s.dis->remote_entities().resynced());
}

// (Each Sim is large: one per test keeps the stack small.)
TEST(DisComponent, RestartedPeerIsTakenBackAfterTheResyncWait) {
  // A peer that sends every 2 s restarts (its clock starts again from 0): its first PDU
  // after the restart arrives more than resync_s after the last accepted one: taken at once.
  const EntityId id{9, 9, 100};
  const int64_t kMin = 60'000'000'000;
  Sim r(config(1), straight(0, 0));
  r.source.add(1, es_from(5, id, {0, 0, 0}, 30 * kMin));
  r.source.add(101, es_from(5, id, {50, 0, 0}, 1'000'000'000));  // 2 s later, clock restarted
  r.ticks(103);
  const RemoteEntity* e = r.dis->remote_entities().find(id);
  CHECK(e != nullptr);
  DOUBLES_EQUAL(50.0, r.dis->remote_entities().pos_ned(*e).x(), 1e-3);
  LONGS_EQUAL(0, r.dis->stats().out_of_order);
  LONGS_EQUAL(1, r.dis->remote_entities().resynced());
}

TEST(DisComponent, GenuineReorderingIsStillRefused) {
  // A PDU 20 ms older arrives after its successor: refused as out of order.
  const EntityId id{9, 9, 100};
  Sim o(config(1), straight(0, 0));
  o.source.add(1, es_from(5, id, {0, 0, 0}, 1'000'000'000));
  o.source.add(2, es_from(5, id, {2, 0, 0}, 1'040'000'000));
  o.source.add(3, es_from(5, id, {1, 0, 0}, 1'020'000'000));
  o.ticks(5);
  const RemoteEntity* e = o.dis->remote_entities().find(id);
  CHECK(e != nullptr);
  LONGS_EQUAL(1, o.dis->stats().out_of_order);
  LONGS_EQUAL(2, e->updates);
}

// Issue 10: a Detonation from another simulation within lethal range of the own ship is
// counted by the weapons, sets the own ship's damage appearance (sent at once) and an alarm;
// one far away is counted only.
TEST(DisComponent, RemoteDetonationNearOwnShipSetsDamageAppearance) {
  Sim sim(config(42), straight(0, 0));
  keel::kernel::weapons::WeaponsConfig wc;
  wc.enabled = true;
  wc.own_lethal_m = 50;
  keel::kernel::ControlState ctl;
  DisWeapons net(*sim.dis, kOrigin);
  keel::kernel::weapons::WeaponsComponent w(wc, ctl, sim.own, nullptr, nullptr, &net, nullptr, nullptr,
                                             sim.k.rejections());
  sim.k.add_component(&w);
  auto det_at = [](const dynamics::Vec3& ned) {
    Detonation d;
    d.header.exercise = 5;
    d.firing = {50, 60, 1};
    d.target = {7, 11, 42};
    d.munition = {50, 60, 900};
    d.event = {50, 60, 3};
    const dynamics::Vec3 e = kOrigin.ecef_from_ned(ned);
    d.location_m = {e.x(), e.y(), e.z()};
    d.descriptor = {{2, 7, 222, 1, 1, 0, 0}, 1000, 3000, 1, 0};
    d.result = 5;
    return bytes_of(d);
  };
  sim.source.add(5, det_at({0, 800, 40}));  // 800 m off: counted, no damage
  sim.source.add(20, det_at({1, 5, 40}));   // beside the own ship (4 m/s north, 40 m deep)
  sim.k.freeze();
  sim.ticks(10);
  UNSIGNED_LONGS_EQUAL(1, w.remote_detonations());
  UNSIGNED_LONGS_EQUAL(0, w.own_hits());
  sim.ticks(15);
  UNSIGNED_LONGS_EQUAL(2, w.remote_detonations());
  UNSIGNED_LONGS_EQUAL(1, w.own_hits());
  CHECK((w.readout().alarms & keel::kernel::weapons::kAlarmOwnShipHit) != 0);
  UNSIGNED_LONGS_EQUAL(3, w.readout().damage);
  // The own ship's last Entity State shows damage = destroyed (general appearance bits 3-4).
  EntityState last;
  bool found = false;
  for (size_t i = sim.sink.count(); i-- > 0;) {
    const auto d = sim.sink.get(i);
    if (d[2] != 1) continue;
    CHECK(decode(d, last) == Error::kOk);
    found = true;
    break;
  }
  CHECK(found);
  UNSIGNED_LONGS_EQUAL(3, (last.appearance >> 3) & 3u);
  UNSIGNED_LONGS_EQUAL(2, sim.dis->stats().detonation_received);
}
