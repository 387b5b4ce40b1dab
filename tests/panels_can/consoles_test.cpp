// CanConsoles through the kernel with the real crew arbiter: console frames built and
// signed exactly as keel-console builds them, drained as kCanFrame inputs, decoded in the
// kernel thread. Refusals by reason with the CAN id; master-state frames out.
#include <CppUTest/TestHarness.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "kernel/alloc_counter.hpp"
#include "kernel/clock.hpp"
#include "kernel/crew/arbiter.hpp"
#include "kernel/io_alarms.hpp"
#include "kernel/kernel.hpp"
#include "panels_can/codec.hpp"
#include "panels_can/console_frames.hpp"
#include "panels_can/consoles.hpp"
#include "panels_can/keel_consoles.hpp"

using namespace keel;
using namespace keel::panels_can;
namespace crew = keel::kernel::crew;
using kernel::Field;

namespace {

class FrameSource final : public kernel::InputSource {
 public:
  struct Item {
    uint64_t tick;
    hal::CanFrame frame;
  };
  std::vector<Item> items;
  size_t next = 0;
  void poll(uint64_t tick, int64_t, kernel::InputBatch& batch) noexcept override {
    std::array<uint8_t, hal::kCanWireMax> w{};
    while (next < items.size() && items[next].tick <= tick) {
      const size_t n = hal::to_wire(items[next].frame, w);
      if (batch.push(kernel::InputKind::kCanFrame, 0, 0, {w.data(), n}) != Status::kOk) return;
      ++next;
    }
  }
};

class RecordingTx final : public hal::CanTx {
 public:
  std::vector<hal::CanFrame> frames;
  size_t flushes = 0;
  bool transmit(const hal::CanFrame& f) noexcept override {
    if (frames.size() < frames.capacity()) frames.push_back(f);
    return true;
  }
  void flush() noexcept override { ++flushes; }
};

struct Rig {
  kernel::SimClock clock;
  std::unique_ptr<kernel::Kernel> kernel;
  kernel::ControlState ctl;
  kernel::OwnShip own;
  crew::CrewConfig cfg;
  std::unique_ptr<crew::Arbiter> arb;
  std::unique_ptr<CanConsoles> can;
  std::unique_ptr<CanMasterOut> master_out;
  FrameSource src;
  RecordingTx tx;
  std::map<int, crew::Signer> signers;

  explicit Rig(std::initializer_list<int> stations) {
    for (int id : stations) {
      crew::StationKey k;
      k.id = static_cast<uint8_t>(id);
      k.name = "console-" + std::to_string(id);
      for (size_t i = 0; i < k.key.size(); ++i) k.key[i] = static_cast<uint8_t>(static_cast<size_t>(id) * 31 + i * 7);
      cfg.keys.push_back(k);
      std::string err;
      CHECK(signers[id].configure(k.id, k.key, err));
    }
    cfg.keys_loaded = true;
    kernel::KernelConfig kc;
    kc.rate_hz = 50;
    kernel = std::make_unique<kernel::Kernel>(kc, clock);
    tx.frames.reserve(100000);
  }
  void start() {
    std::stable_sort(src.items.begin(), src.items.end(), [](const auto& a, const auto& b) { return a.tick < b.tick; });
    arb = std::make_unique<crew::Arbiter>(cfg, ctl, own, kernel->rejections());
    std::string err;
    CHECK_TRUE_TEXT(arb->configure(err), err.c_str());
    can = std::make_unique<CanConsoles>(ConsolesConfig{}, *arb, kernel->rejections());
    arb->watch_bus(can.get());
    master_out = std::make_unique<CanMasterOut>(ConsolesConfig{}, *arb, *can, own, &tx);
    kernel->add_source(&src);
    kernel->add_component(can.get());
    kernel->add_component(arb.get());
    kernel->add_component(master_out.get());
    kernel->freeze();
  }
  void run(uint64_t ticks) {
    for (uint64_t i = 0; i < ticks; ++i) kernel->run_one_tick();
  }
  uint64_t count(const char* r) const { return kernel->rejections().count_of(r); }

  // A console frame of message `mi` from `station`, signed with the station's next counter.
  hal::CanFrame frame(size_t mi, int station, std::initializer_list<std::pair<const char*, double>> values,
                      bool sign = true) {
    ConsoleFrameBuilder b(dbc::kMessages[mi], static_cast<uint8_t>(station));
    for (auto [n, v] : values) CHECK_TRUE_TEXT(b.set(n, v), n);
    if (sign) CHECK(sign_classic(b, signers.at(station), signers.at(station).next_counter()));
    return b.frame();
  }
  void add(uint64_t tick, const hal::CanFrame& f) { src.items.push_back({tick, f}); }
  void claim(uint64_t tick, int station, double role) {
    add(tick, frame(dbc::kRoleRequest, station, {{"role", role}, {"request", 1}}));
  }
  void heartbeats(int station, uint64_t from, uint64_t to, uint64_t every = 5) {
    for (uint64_t t = from; t <= to; t += every) add(t, frame(dbc::kHeartbeat, station, {{"console_kind", 1}}));
  }
  // The last master-state frame with this id the component sent.
  const hal::CanFrame* last_sent(uint32_t id) const {
    for (auto it = tx.frames.rbegin(); it != tx.frames.rend(); ++it) {
      if (it->id == id) return &*it;
    }
    return nullptr;
  }
  double sent_signal(size_t mi, size_t sig) const {
    const hal::CanFrame* f = last_sent(dbc::kMessages[mi].id);
    CHECK(f != nullptr);
    const SignalDef& s = dbc::kMessages[mi].signals[sig];
    return physical(s, get_raw(f->payload(), s));
  }
};

// Frames are signed in the order they are added, so tests add them in tick order.

}  // namespace

TEST_GROUP(CanConsoles){};

TEST(CanConsoles, AuthenticatedRudderOrderFromTheHelmStationIsAppliedAndShownInTheMasterState) {
  Rig rig({1});
  rig.add(1, rig.frame(dbc::kHeartbeat, 1, {{"console_kind", 1}}));
  rig.claim(2, 1, 0);
  rig.add(4, rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 15.0}, {"stern_planes_deg", -5.0}}));
  rig.add(5, rig.frame(dbc::kHelmThrottle, 1, {{"eot", 4}, {"rpm", 120}}));
  rig.start();
  rig.run(10);
  LONGS_EQUAL(1, rig.arb->holder(crew::Role::kHelmsman));
  DOUBLES_EQUAL(15.0, rig.ctl.get(Field::kRudderDeg), 1e-9);
  DOUBLES_EQUAL(-5.0, rig.ctl.get(Field::kSternPlanesDeg), 1e-9);
  DOUBLES_EQUAL(4.0, rig.ctl.get(Field::kEot), 0);
  DOUBLES_EQUAL(120.0, rig.ctl.get(Field::kRpm), 1e-9);
  UNSIGNED_LONGS_EQUAL(0, rig.kernel->rejections().total());
  DOUBLES_EQUAL(15.0, rig.sent_signal(dbc::kMsHelm, dbc::MsHelm::rudder_deg), 1e-9);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsHelm, dbc::MsHelm::helm_holder), 0);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::helm_holder), 0);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsStation, dbc::MsStation::roles_held), 0);
  UNSIGNED_LONGS_EQUAL(4, rig.can->frames_accepted());
}

TEST(CanConsoles, StationWithoutTheRoleIsRefusedAndCounted) {
  Rig rig({1, 3});
  rig.claim(1, 1, 0);
  rig.add(3, rig.frame(dbc::kHelmSurfaces, 3, {{"rudder_deg", 20.0}}));
  rig.start();
  rig.run(5);
  DOUBLES_EQUAL(0.0, rig.ctl.get(Field::kRudderDeg), 0);
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.not_holder"));
}

TEST(CanConsoles, BadMacIsRefusedAndCountedWithTheCanId) {
  Rig rig({1});
  rig.claim(1, 1, 0);
  hal::CanFrame f = rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 20.0}});
  f.data[6] ^= 0x01;  // one bit of the MAC
  rig.add(3, f);
  rig.start();
  rig.run(5);
  DOUBLES_EQUAL(0.0, rig.ctl.get(Field::kRudderDeg), 0);
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.bad_mac"));
  kernel::Event e;
  bool found = false;
  while (rig.kernel->rejections().next_event(e)) {
    if (rig.kernel->rejections().name(e.reason) == "crew.bad_mac") {
      UNSIGNED_LONGS_EQUAL(0x121, e.subject);
      STRCMP_EQUAL("HelmSurfaces", e.detail.data());
      found = true;
    }
  }
  CHECK_TRUE(found);
  UNSIGNED_LONGS_EQUAL(1, rig.can->station(1).refused);
}

TEST(CanConsoles, AReplayedFrameIsRefused) {
  Rig rig({1});
  rig.claim(1, 1, 0);
  const hal::CanFrame f = rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 10.0}});
  rig.add(3, f);
  rig.add(4, rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 5.0}}));
  rig.add(6, f);  // recorded and sent again by an attacker
  rig.start();
  rig.run(8);
  DOUBLES_EQUAL(5.0, rig.ctl.get(Field::kRudderDeg), 1e-9);
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.replay"));
}

TEST(CanConsoles, UnknownIdsWrongLengthsAndStationZeroAreCountedWithTheCanId) {
  Rig rig({1});
  hal::CanFrame unknown;
  unknown.id = 0x1A3;
  unknown.len = 8;
  rig.add(1, unknown);
  hal::CanFrame shortf = rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 1.0}});
  shortf.len = 7;
  rig.add(1, shortf);
  hal::CanFrame st0 = rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 1.0}});
  st0.id = 0x120;
  rig.add(1, st0);
  hal::CanFrame rtr;
  rtr.id = 0x121;
  rtr.flags = hal::kCanRemote;
  rig.add(1, rtr);
  hal::CanFrame fd = rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 1.0}});
  fd.flags = hal::kCanFd;
  rig.add(1, fd);
  hal::CanFrame other;  // outside the console range: someone else's traffic
  other.id = 0x7DF;
  other.len = 8;
  rig.add(1, other);
  hal::CanFrame echo;  // a master-state frame (another Keel, or our own echo)
  echo.id = 0x500;
  echo.len = 8;
  rig.add(1, echo);
  rig.start();
  rig.run(3);
  UNSIGNED_LONGS_EQUAL(2, rig.count("can.unknown_id"));  // 0x1A3 and the remote frame
  UNSIGNED_LONGS_EQUAL(2, rig.count("can.bad_length"));  // 7 bytes; FD format
  UNSIGNED_LONGS_EQUAL(1, rig.count("can.bad_station"));
  UNSIGNED_LONGS_EQUAL(5, rig.kernel->rejections().total());
  kernel::Event e;
  std::vector<uint32_t> subjects;
  std::string unknown_detail;
  while (rig.kernel->rejections().next_event(e)) {
    subjects.push_back(e.subject);
    if (e.subject == 0x1A3u) unknown_detail = e.detail.data();
  }
  // Issue 15 item 15: the detail was cut to "... not in keel_consoles.db" (48-byte field).
  STRCMP_EQUAL("id in the console range not in keel_consoles.dbc", unknown_detail.c_str());
  CHECK(std::find(subjects.begin(), subjects.end(), 0x1A3u) != subjects.end());
  CHECK(std::find(subjects.begin(), subjects.end(), 0x120u) != subjects.end());
}

TEST(CanConsoles, OutOfRangeSignalIsRefusedAndNothingApplies) {
  Rig rig({1});
  rig.claim(1, 1, 0);
  // rudder raw 700 = 35 deg, beyond the DBC's [-30|30]; stern planes in range.
  ConsoleFrameBuilder b(dbc::kMessages[dbc::kHelmSurfaces], 1);
  CHECK(b.set("stern_planes_deg", 3.0));
  hal::CanFrame f = b.frame();
  set_raw({f.data.data(), 8}, dbc::kMessages[dbc::kHelmSurfaces].signals[dbc::HelmSurfaces::rudder_deg], 700);
  // Signed as the console would sign it: authentic, but out of range.
  std::array<uint8_t, crew::kMacBytes> mac{};
  uint64_t fresh = 0;
  const uint64_t counter = rig.signers.at(1).next_counter();
  const auto layout = classic_layout(dbc::kMessages[dbc::kHelmSurfaces]);
  CHECK(rig.signers.at(1).mac_classic(0, 0x121, counter, layout, {f.data.data(), 4}, fresh, {mac.data(), 3}));
  f.data[4] = static_cast<uint8_t>(fresh);
  f.data[5] = mac[0];
  f.data[6] = mac[1];
  f.data[7] = mac[2];
  rig.add(3, f);
  rig.start();
  rig.run(5);
  UNSIGNED_LONGS_EQUAL(1, rig.count("can.out_of_range"));
  DOUBLES_EQUAL(0.0, rig.ctl.get(Field::kSternPlanesDeg), 0);  // the whole frame is refused
  UNSIGNED_LONGS_EQUAL(0, rig.count("crew.bad_mac"));
}

TEST(CanConsoles, ASilentConsoleHandsTheHelmToTheAutohelm) {
  Rig rig({1});
  rig.add(1, rig.frame(dbc::kHeartbeat, 1, {{"console_kind", 1}}));
  rig.claim(2, 1, 0);
  rig.heartbeats(1, 5, 50);  // 1 s of heartbeats, then silence
  rig.start();
  rig.run(60);
  LONGS_EQUAL(1, rig.arb->holder(crew::Role::kHelmsman));
  rig.run(60);  // heartbeat_timeout_s = 1 s after the last one
  CHECK(rig.arb->holder(crew::Role::kHelmsman) != 1);
  CHECK_TRUE(rig.arb->autohelm_engaged());
  rig.run(10);
  DOUBLES_EQUAL(crew::kAutohelmHolder, rig.sent_signal(dbc::kMsHelm, dbc::MsHelm::helm_holder), 0);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_console_lost), 0);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_autohelm), 0);
  UNSIGNED_LONGS_EQUAL(11, rig.can->station(1).heartbeats);
}

TEST(CanConsoles, AHeartbeatResynchronisesAConsoleWhoseCounterRanAhead) {
  Rig rig({1});
  rig.claim(1, 1, 0);
  rig.signers.at(1).set_counter(100000);  // e.g. a console that restarted from a saved counter
  rig.add(3, rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 7.0}}));  // 8-bit freshness: too far ahead
  rig.add(4, rig.frame(dbc::kHeartbeat, 1, {{"console_kind", 1}}));     // 32-bit freshness: resync
  rig.add(5, rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 9.0}}));
  rig.start();
  rig.run(7);
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.bad_mac") + rig.count("crew.out_of_window"));
  DOUBLES_EQUAL(9.0, rig.ctl.get(Field::kRudderDeg), 1e-9);
}

TEST(CanConsoles, ErrorFramesDriveTheBusStateShownInTheMasterState) {
  Rig rig({1});
  hal::CanFrame off;
  off.id = hal::kCanErrBusOff;
  off.flags = hal::kCanError;
  off.len = 8;
  rig.add(2, off);
  hal::CanFrame restarted = off;
  restarted.id = hal::kCanErrRestarted;
  rig.add(20, restarted);
  rig.start();
  rig.run(8);
  CHECK(rig.can->bus_state() == hal::BusState::kBusOff);
  UNSIGNED_LONGS_EQUAL(1, rig.can->bus_off_events());
  DOUBLES_EQUAL(3.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::bus_state), 0);
  // The master state carries it too (DDS panels and the summary see it, not only consoles on
  // the bus that is off), held as the consoles show it, 2 s after the last bus-off.
  CHECK((rig.arb->last_master().alarms & crew::kAlarmCanBusOff) != 0);
  rig.run(90);  // tick 98: restarted at 20, still within the hold
  CHECK((rig.arb->last_master().alarms & crew::kAlarmCanBusOff) != 0);
  rig.run(10);  // tick 108: 2.1 s after the bus-off
  CHECK(rig.can->bus_state() == hal::BusState::kActive);
  CHECK((rig.arb->last_master().alarms & crew::kAlarmCanBusOff) == 0);
  UNSIGNED_LONGS_EQUAL(0, rig.kernel->rejections().total());
}

// Issue 15 item 11: a bus-off a cannelloni peer reports (flagged kCanBridged by the port) is
// the remote bus's, unauthenticated: counted and shown as the advisory remote_bus_state with
// its reason, never as Keel's bus_state or a bus-off event.
TEST(CanConsoles, ABridgedBusOffIsAdvisoryAndNeverRaisesTheBusOffAlarm) {
  Rig rig({1});
  hal::CanFrame off;
  off.id = hal::kCanErrBusOff;
  off.flags = hal::kCanError | hal::kCanBridged;
  off.len = 8;
  for (uint64_t t = 2; t < 6; ++t) rig.add(t, off);
  rig.start();
  rig.run(8);
  CHECK(rig.can->bus_state() == hal::BusState::kActive);
  UNSIGNED_LONGS_EQUAL(0, rig.can->bus_off_events());
  UNSIGNED_LONGS_EQUAL(0, rig.can->error_frames());
  UNSIGNED_LONGS_EQUAL(4, rig.can->remote_error_frames());
  UNSIGNED_LONGS_EQUAL(1, rig.can->remote_bus_off_reports());
  CHECK(rig.can->remote_bus_state() == hal::BusState::kBusOff);
  CHECK(rig.can->remote_bus_reason() == RemoteBusReason::kBusOff);
  DOUBLES_EQUAL(0.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::bus_state), 0);
  DOUBLES_EQUAL(3.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::remote_bus_state), 0);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::remote_bus_reason), 0);
  CHECK((rig.arb->last_master().alarms & crew::kAlarmCanBusOff) == 0);
  UNSIGNED_LONGS_EQUAL(0, rig.kernel->rejections().total());
}

TEST(CanConsoles, MasterStateGoesOutEveryPeriodAndOnChange) {
  Rig rig({1});
  rig.claim(1, 1, 0);
  rig.add(12, rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", 3.0}}));
  rig.start();
  rig.run(2);  // tick 0: first period; tick 1: the claim changes the holder (on change)
  const size_t per_send = 12 + 1;  // twelve frames (with MsMark, MsSolution, MsTubes, MsTdc, MsFireControl) + one MsStation for the configured station
  UNSIGNED_LONGS_EQUAL(2 * per_send, rig.tx.frames.size());
  rig.run(9);  // ticks 2..10: a period (100 ms) after the last send (tick 1): tick 6
  UNSIGNED_LONGS_EQUAL(3 * per_send, rig.tx.frames.size());
  rig.run(2);  // tick 11: period; tick 12: the rudder changes -> on change
  UNSIGNED_LONGS_EQUAL(5 * per_send, rig.tx.frames.size());
  UNSIGNED_LONGS_EQUAL(5, rig.tx.flushes);
}

TEST(CanConsoles, FramesOfOneMessageInOneTickCoalesceExceptMomentaryEdges) {
  Rig rig({3});
  rig.claim(1, 3, 2);  // weapons
  for (int i = 0; i < 200; ++i) {
    const double fire = (i == 100) ? 1.0 : 0.0;  // one press inside the burst: 0 -> 1 -> 0
    rig.add(3, rig.frame(dbc::kWeaponsTorpedo, 3, {{"tube", 2}, {"torpedo_course_deg", (i % 90) * 1.0 + 0.5},
                                                   {"torpedo_fire", fire}}));
  }
  rig.start();
  rig.run(5);
  LONGS_EQUAL(3, rig.arb->holder(crew::Role::kWeapons));
  DOUBLES_EQUAL(199 % 90 + 0.5, rig.ctl.get(Field::kTorpedoCourseDeg), 1e-9);
  DOUBLES_EQUAL(2.0, rig.ctl.get(Field::kTube), 0);
  UNSIGNED_LONGS_EQUAL(0, rig.count("crew.queue_full"));
  UNSIGNED_LONGS_EQUAL(197, rig.can->frames_coalesced());  // the 0 -> 1 and 1 -> 0 edges were kept
}

TEST(CanConsoles, NoAllocationAfterFreezeWithFramesEveryTick) {
  Rig rig({1, 2});
  rig.add(0, rig.frame(dbc::kHeartbeat, 1, {{"console_kind", 1}}));
  rig.claim(0, 1, 0);
  for (uint64_t t = 1; t < 10000; ++t) {
    rig.add(t, rig.frame(dbc::kHelmSurfaces, 1, {{"rudder_deg", static_cast<double>(t % 40) - 20.0}}));
    if (t % 5 == 0) rig.add(t, rig.frame(dbc::kHeartbeat, 1, {{"console_kind", 1}}));
    if (t % 7 == 0) rig.add(t, rig.frame(dbc::kHelmSurfaces, 2, {{"rudder_deg", 1.0}}));  // refused
  }
  rig.tx.frames.reserve(200000);
  rig.start();
  const auto base = alloc::this_thread();
  rig.run(10000);
  const auto d = alloc::delta(base);
  UNSIGNED_LONGS_EQUAL(0, d.allocs);
  UNSIGNED_LONGS_EQUAL(0, d.frees);
  CHECK(rig.count("crew.not_holder") > 1000);
  CHECK(rig.can->frames_accepted() > 10000);
}

// The I/O and deadline alarms of the master state reach the consoles on MsCrew (they were
// shown on DDS and in the summary only): set while raised, cleared when they clear.
TEST(CanConsoles, MsCrewCarriesTheIoAndDeadlineAlarms) {
  Rig rig({1});
  rig.start();
  kernel::IoAlarms io;
  kernel::TickStats stats;
  rig.arb->watch_io_alarms(&io);
  rig.arb->watch_deadline(&stats);
  rig.run(10);
  DOUBLES_EQUAL(0.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_log_write_failed), 0);
  DOUBLES_EQUAL(0.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_dis_send_failed), 0);
  DOUBLES_EQUAL(0.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_deadline_missed), 0);
  io.bits.store(kernel::kIoAlarmLogWrite | kernel::kIoAlarmDisSend);
  stats.overruns = 1;
  rig.run(10);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_log_write_failed), 0);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_dis_send_failed), 0);
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_deadline_missed), 0);
  io.bits.store(kernel::kIoAlarmLogWrite);  // DIS sends work again; the log alarm is latched
  rig.run(static_cast<uint64_t>(rig.cfg.alarm_hold_s * 50) + 10);  // the deadline alarm's hold expires
  DOUBLES_EQUAL(1.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_log_write_failed), 0);
  DOUBLES_EQUAL(0.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_dis_send_failed), 0);
  DOUBLES_EQUAL(0.0, rig.sent_signal(dbc::kMsCrew, dbc::MsCrew::alarm_deadline_missed), 0);
}
