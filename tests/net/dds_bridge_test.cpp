// The DDS bridge against real Cyclone DDS in this process (loopback configuration):
// samples reach a reader with the values the kernel handed off, ControlInput samples
// become kControlInput inputs byte for byte, the kernel thread does not allocate over
// 10,000 ticks with DDS attached, and the QoS is the documented one.
#include <CppUTest/TestHarness.h>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "kernel/alloc_counter.hpp"
#include "kernel/clock.hpp"
#include "kernel/crew/arbiter.hpp"
#include "kernel/kernel.hpp"
#include "net/dds/bridge.hpp"
#include "net/dds/participant.hpp"
#include "net/dds/samples.hpp"

using namespace keel;
using namespace keel::net::dds;

namespace {

// A domain of our own: other Keel test runs on this host's loopback stay out of it.
uint32_t test_domain() { return 100u + static_cast<uint32_t>(getpid()) % 100u; }

// Writes a known own-ship state each tick, as the vehicle component will.
class FakeVehicle final : public kernel::Component {
 public:
  explicit FakeVehicle(kernel::OwnShip& s) : s_(s) {}
  [[nodiscard]] std::string_view name() const noexcept override { return "fake-vehicle"; }
  void step(const kernel::TickContext& ctx) noexcept override { expected(ctx.tick, s_); }
  static void expected(uint64_t tick, kernel::OwnShip& s) noexcept {
    const double t = static_cast<double>(tick);
    s.t_sample_ns = static_cast<int64_t>(tick) * 20'000'000;
    s.pos_ned_m = {t, 2 * t, 100 + 0.5 * t};
    s.heading_rad = 0.001 * t;
    s.speed_mps = 5 + 0.01 * t;
    s.rudder_rad = -0.1;
    s.rpm = 150;
    s.q_ned_body = {1, 0, 0, 0.25};
    s.surfaced = false;
  }

 private:
  kernel::OwnShip& s_;
};

// Pushes a sonar waterfall row every 10th tick into the bridge's ring, as the sensors
// component does at its row interval (kernel/sensors/sensors.hpp).
class FakeWaterfall final : public kernel::Component {
 public:
  kernel::sensors::WaterfallRing ring;
  [[nodiscard]] std::string_view name() const noexcept override { return "fake-waterfall"; }
  void step(const kernel::TickContext& ctx) noexcept override {
    if (ctx.tick % 10 != 0) return;
    expected(ctx.tick / 10 + 1, row_);
    ring.push(row_);
  }
  static void expected(uint64_t seq, kernel::sensors::WaterfallRow& r) noexcept {
    r.seq = seq;
    r.t_sample_ns = static_cast<int64_t>(seq - 1) * 200'000'000;
    r.interval_s = 0.2f;
    r.beamwidth_deg = 8.0f;
    r.own_heading_deg = static_cast<float>(seq);
    r.noise_db = 40.0f;
    for (size_t b = 0; b < r.level_db.size(); ++b) r.level_db[b] = 40.0f + 0.1f * static_cast<float>(b + seq);
  }

 private:
  kernel::sensors::WaterfallRow row_{};
};

// Calls `done` every 5 ms until it returns true or `timeout` has passed; returns whether it did.
template <typename Pred>
bool wait_until(Pred done, std::chrono::milliseconds timeout) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!done()) {
    if (std::chrono::steady_clock::now() - t0 >= timeout) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

template <typename Msg>
std::vector<Msg> take_until(dds_entity_t reader, size_t want, double timeout_s) {
  std::vector<Msg> out;
  const dds_entity_t ws = dds_create_waitset(dds_get_participant(reader));
  const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  (void)dds_waitset_attach(ws, rc, reader);
  const auto t0 = std::chrono::steady_clock::now();
  while (out.size() < want &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    (void)dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
    Msg m{};
    void* p = &m;
    dds_sample_info_t si{};
    while (dds_take(reader, &p, &si, 1, 1) == 1) {
      if (si.valid_data) out.push_back(m);
    }
  }
  (void)dds_delete(ws);
  return out;
}

struct Rig {
  kernel::SimClock clock;
  kernel::KernelConfig kc;
  std::unique_ptr<kernel::Kernel> k;
  kernel::OwnShip own;
  std::unique_ptr<FakeVehicle> vehicle;
  std::unique_ptr<FakeWaterfall> waterfall = std::make_unique<FakeWaterfall>();
  std::unique_ptr<Bridge> bridge;

  explicit Rig(uint64_t max_ticks = 0) {
    kc.rate_hz = 50;
    kc.max_ticks = max_ticks;
    k = std::make_unique<kernel::Kernel>(kc, clock);
    vehicle = std::make_unique<FakeVehicle>(own);
    DdsConfig cfg;
    cfg.domain_id = test_domain();
    Feeds feeds;
    feeds.ownship = &own;
    feeds.kernel = k.get();
    feeds.waterfall = &waterfall->ring;
    feeds.own_id = {7, 3101, 9};
    std::string err;
    bridge = Bridge::create(cfg, feeds, kc.rate_hz, err);
    if (!bridge) FAIL(err.c_str());
    k->add_source(bridge.get());
    k->add_component(vehicle.get());
    k->add_component(waterfall.get());
    k->add_component(bridge.get());
    k->freeze();
  }
};

}  // namespace

TEST_GROUP(DdsBridge){};

TEST(DdsBridge, VehicleStateSamplesCarryTheTickState) {
  std::string err;
  auto pp = Participant::create(test_domain(), err);
  CHECK_TEXT(pp != nullptr, err.c_str());
  const dds_entity_t reader = pp->reader(Topic::kVehicleState, err, 256);
  CHECK_TEXT(reader > 0, err.c_str());
  Rig rig;
  for (int i = 0; i < 50; ++i) {
    rig.k->run_one_tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // pacing, not synchronisation
  }
  rig.bridge->stop();  // dds-pub writes what the ring still holds before it exits
  const auto s = rig.bridge->stats();
  const uint64_t written = s.written[static_cast<size_t>(Topic::kVehicleState)];
  const auto got = take_until<VehicleStateMsg>(reader, written, 5.0);
  // Under load dds-pub may fall behind and the latest-value ring overwrites: every sample is
  // written or counted as dropped, at least the last is written, and none is wrong.
  LONGS_EQUAL(50, s.handed_off[static_cast<size_t>(Topic::kVehicleState)]);
  CHECK_EQUAL(50u, written + s.ring_dropped[static_cast<size_t>(Topic::kVehicleState)]);
  CHECK(written >= 1);
  CHECK(!got.empty() && got.size() <= written);
  for (const auto& m : got) {
    kernel::OwnShip e;
    FakeVehicle::expected(m.tick, e);
    VehicleStateMsg want{};
    fill_vehicle_state(e, m.tick, want);
    MEMCMP_EQUAL(&want, &m, sizeof m);
  }
}

// Waterfall rows from the sensors' ring: every row written (or counted as dropped), each
// sample the row handed off, keyed by the own ship's DIS entity id.
TEST(DdsBridge, SonarWaterfallRowsArriveKeyedByTheOwnShip) {
  std::string err;
  auto pp = Participant::create(test_domain(), err);
  CHECK_TEXT(pp != nullptr, err.c_str());
  const dds_entity_t reader = pp->reader(Topic::kSonarWaterfall, err, 256);
  CHECK_TEXT(reader > 0, err.c_str());
  Rig rig;
  for (int i = 0; i < 100; ++i) {
    rig.k->run_one_tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // pacing, not synchronisation
  }
  rig.bridge->stop();
  const auto s = rig.bridge->stats();
  const auto t = static_cast<size_t>(Topic::kSonarWaterfall);
  LONGS_EQUAL(10, s.handed_off[t]);
  CHECK_EQUAL(10u, s.written[t] + s.ring_dropped[t]);
  CHECK(s.written[t] >= 1);
  // Transient local, keep last 64: rows written before the reader was matched still arrive.
  const auto got = take_until<SonarWaterfallMsg>(reader, s.written[t], 5.0);
  LONGS_EQUAL(s.written[t], got.size());
  uint64_t last_seq = 0;
  for (const auto& m : got) {
    CHECK(m.seq > last_seq);
    last_seq = m.seq;
    kernel::sensors::WaterfallRow r;
    FakeWaterfall::expected(m.seq, r);
    SonarWaterfallMsg want{};
    fill_sonar_waterfall(r, {7, 3101, 9}, want);
    MEMCMP_EQUAL(&want, &m, sizeof m);
    LONGS_EQUAL(7, m.site);
    LONGS_EQUAL(3101, m.application);
    LONGS_EQUAL(9, m.entity);
    DOUBLES_EQUAL(2.0, m.bin_width_deg, 0.0);
  }
  LONGS_EQUAL(10, last_seq);  // the last row is always written
}

TEST(DdsBridge, HealthReportsTickStatisticsAndRefusals) {
  std::string err;
  auto pp = Participant::create(test_domain(), err);
  const dds_entity_t reader = pp->reader(Topic::kHealth, err, 16);
  CHECK_TEXT(reader > 0, err.c_str());
  Rig rig;
  const auto reason = rig.k->rejections().reason("test.refused");
  rig.k->rejections().count(reason, 0, 1, "a test refusal");
  rig.k->rejections().count(reason, 0, 1, "a test refusal");
  for (int i = 0; i < 51; ++i) rig.k->run_one_tick();  // health at ticks 0 and 50 (1 Hz)
  const auto got = take_until<KernelHealthMsg>(reader, 2, 5.0);
  CHECK(!got.empty());
  const KernelHealthMsg& h = got.back();
  CHECK(h.tick == 0 || h.tick == 50);
  DOUBLES_EQUAL(50.0, h.rate_hz, 0);
  LONGS_EQUAL(2, h.refused_total);
  LONGS_EQUAL(1, h.refusal_count);
  STRCMP_EQUAL("test.refused", reinterpret_cast<const char*>(h.refusals[0].reason));
  LONGS_EQUAL(2, h.refusals[0].count);
}

TEST(DdsBridge, ControlInputArrivesAsCrewWireBytes) {
  Rig rig;
  std::string err;
  auto pp = Participant::create(test_domain(), err);
  const dds_entity_t w = pp->writer(Topic::kControlInput, err);
  CHECK_TEXT(w > 0, err.c_str());
  ControlInputFields f;
  f.type = 1;
  f.station = 3;
  f.role = 0;
  f.counter = 42;
  f.payload_size = 10;
  f.payload[0] = 1;
  f.mac_size = 16;
  for (size_t i = 0; i < 16; ++i) f.mac[i] = static_cast<uint8_t>(i * 7);
  ControlInputMsg msg;
  to_msg(f, msg);
  CHECK(dds_write(w, &msg) == DDS_RETCODE_OK);
  std::array<uint8_t, kControlWireMax> want{};
  const size_t n = assemble_wire(f, want);

  auto batch = std::make_unique<kernel::InputBatch>();
  const bool seen = wait_until(
      [&] {
        batch->clear(0);
        rig.bridge->poll(0, 0, *batch);
        for (size_t i = 0; i < batch->size(); ++i) {
          const auto in = (*batch)[i];
          CHECK(in.header.kind == kernel::InputKind::kControlInput);
          LONGS_EQUAL(n, in.bytes.size());
          MEMCMP_EQUAL(want.data(), in.bytes.data(), n);
        }
        return batch->size() > 0;
      },
      std::chrono::seconds(5));
  CHECK_TEXT(seen, "no kControlInput within 5 s");
  LONGS_EQUAL(1, rig.bridge->stats().control_received);
}

// A panel that outruns the kernel (issue 15 item 6): each publisher (DDS writer) may have
// kControlShare samples admitted and not yet handed to the kernel (here: in the receive
// ring) at once; beyond that its samples are dropped and counted on its slot, and another
// publisher's samples still get in. Nothing offered to Keel's reader goes unaccounted:
// received = delivered + dropped, per publisher and in all.
TEST(DdsBridge, APublisherBeyondItsShareIsDroppedAndCountedAndAnotherStillGetsIn) {
  Rig rig;
  std::string err;
  auto pp = Participant::create(test_domain(), err);
  const dds_entity_t flood = pp->writer(Topic::kControlInput, err);
  const dds_entity_t panel = pp->writer(Topic::kControlInput, err);
  CHECK_TEXT(flood > 0 && panel > 0, err.c_str());
  const bool matched = wait_until(
      [&] {
        dds_publication_matched_status_t a{}, b{};
        (void)dds_get_publication_matched_status(flood, &a);
        (void)dds_get_publication_matched_status(panel, &b);
        return a.current_count > 0 && b.current_count > 0;
      },
      std::chrono::seconds(10));
  CHECK_TEXT(matched, "the bridge's reader did not match within 10 s");
  ControlInputFields f;
  f.payload_size = 1;
  f.mac_size = 16;
  ControlInputMsg msg;
  // Each write waits until the receive thread has taken it (a condition, not a sleep).
  auto write_taken = [&](dds_entity_t w, uint64_t n) {
    for (uint64_t i = 0; i < n; ++i) {
      const uint64_t before = rig.bridge->stats().control_received;
      ++f.counter;
      to_msg(f, msg);
      CHECK(dds_write(w, &msg) == DDS_RETCODE_OK);
      CHECK_TEXT(wait_until(
                     [&] {
                       const BridgeStats s = rig.bridge->stats();
                       uint64_t in_reader = 0;
                       for (const PublisherStats& p : s.publisher) in_reader += p.in_reader;
                       return s.control_received > before && in_reader == 0;
                     },
                     std::chrono::seconds(10)),
                 "the bridge's receive thread did not take a ControlInput within 10 s");
    }
  };
  write_taken(flood, 600);
  const BridgeStats mid = rig.bridge->stats();
  LONGS_EQUAL(600, mid.control_received);
  LONGS_EQUAL(600 - kControlShare, mid.control_dropped);
  LONGS_EQUAL(600 - kControlShare, mid.control_dropped_share);
  LONGS_EQUAL(0, mid.control_delivered);
  write_taken(panel, 10);  // the flood's share is full; the panel's is not
  const BridgeStats full = rig.bridge->stats();
  LONGS_EQUAL(610, full.control_received);
  LONGS_EQUAL(600 - kControlShare, full.control_dropped);
  LONGS_EQUAL(2, full.control_publishers);

  auto batch = std::make_unique<kernel::InputBatch>();
  batch->clear(0);
  rig.bridge->poll(0, 0, *batch);
  LONGS_EQUAL(kControlShare + 10, batch->size());
  const BridgeStats after = rig.bridge->stats();
  LONGS_EQUAL(kControlShare + 10, after.control_delivered);
  CHECK_EQUAL(after.control_received, after.control_delivered + after.control_dropped);
  size_t flood_slots = 0, panel_slots = 0;
  for (const PublisherStats& p : after.publisher) {
    CHECK_EQUAL(p.received, p.delivered + p.dropped_share + p.dropped_ring);
    if (p.received == 600 && p.delivered == kControlShare && p.dropped_share == 600 - kControlShare) ++flood_slots;
    if (p.received == 10 && p.delivered == 10 && p.dropped_share == 0) ++panel_slots;
  }
  LONGS_EQUAL(1, flood_slots);
  LONGS_EQUAL(1, panel_slots);
  // Drained, the flood has its share again.
  write_taken(flood, 3);
  batch->clear(1);
  rig.bridge->poll(1, 0, *batch);
  LONGS_EQUAL(3, batch->size());
}

// The reader's history is shared by every writer (issue 15 item 6): Cyclone asks the
// bridge before storing a sample, and a writer with kControlShare samples admitted and
// not yet handed to the kernel has the rest dropped there and counted (dropped_share),
// so a flood cannot fill the history and another writer's samples are stored at once,
// not refused and left to a resend. The bridge is not started (no dds-sub taking), so
// what is admitted stays in the history: deterministic.
TEST(DdsBridge, AWriterBeyondItsShareIsNotAdmittedToTheReaderAndAnotherStillGetsIn) {
  DdsConfig cfg;
  cfg.domain_id = test_domain();
  std::string err;
  std::unique_ptr<Bridge> bridge = Bridge::create(cfg, Feeds{}, 50, err);
  CHECK_TEXT(bridge != nullptr, err.c_str());
  auto pp = Participant::create(test_domain(), err);
  const dds_entity_t flood = pp->writer(Topic::kControlInput, err);
  const dds_entity_t panel = pp->writer(Topic::kControlInput, err);
  CHECK_TEXT(flood > 0 && panel > 0, err.c_str());
  const bool matched = wait_until(
      [&] {
        dds_publication_matched_status_t a{}, b{};
        (void)dds_get_publication_matched_status(flood, &a);
        (void)dds_get_publication_matched_status(panel, &b);
        return a.current_count > 0 && b.current_count > 0;
      },
      std::chrono::seconds(10));
  CHECK_TEXT(matched, "the bridge's reader did not match within 10 s");
  ControlInputFields f;
  f.payload_size = 1;
  f.mac_size = 16;
  ControlInputMsg msg;
  auto write = [&](dds_entity_t w, uint64_t n) {
    for (uint64_t i = 0; i < n; ++i) {
      ++f.counter;
      to_msg(f, msg);
      CHECK(dds_write(w, &msg) == DDS_RETCODE_OK);
    }
  };
  write(flood, 200);
  // Same-process writers deliver as they write; wait for the reader all the same.
  CHECK_TEXT(wait_until([&] { return bridge->stats().control_received == 200; }, std::chrono::seconds(10)),
             "the flood's 200 samples did not reach the reader within 10 s");
  write(panel, 10);
  CHECK_TEXT(wait_until([&] { return bridge->stats().control_received == 210; }, std::chrono::seconds(10)),
             "the panel's 10 samples did not reach the reader within 10 s");
  const BridgeStats held = bridge->stats();
  LONGS_EQUAL(200 - kControlShare, held.control_dropped_share);
  LONGS_EQUAL(200 - kControlShare, held.control_dropped);
  LONGS_EQUAL(2, held.control_publishers);
  size_t flood_slots = 0, panel_slots = 0;
  for (const PublisherStats& p : held.publisher) {
    if (p.received == 200 && p.in_reader == kControlShare && p.dropped_share == 200 - kControlShare) ++flood_slots;
    if (p.received == 10 && p.in_reader == 10 && p.dropped_share == 0) ++panel_slots;
  }
  LONGS_EQUAL(1, flood_slots);
  LONGS_EQUAL(1, panel_slots);

  bridge->freeze();  // dds-sub takes what was admitted: the flood's share and all the panel's
  auto taken = [&] {
    const BridgeStats s = bridge->stats();
    uint64_t in_reader = 0;
    for (const PublisherStats& p : s.publisher) in_reader += p.in_reader;
    return in_reader == 0;
  };
  CHECK_TEXT(wait_until(taken, std::chrono::seconds(10)), "dds-sub did not take the admitted samples within 10 s");
  auto batch = std::make_unique<kernel::InputBatch>();
  batch->clear(0);
  bridge->poll(0, 0, *batch);
  LONGS_EQUAL(kControlShare + 10, batch->size());
  const BridgeStats after = bridge->stats();
  LONGS_EQUAL(kControlShare + 10, after.control_delivered);
  for (const PublisherStats& p : after.publisher) {
    LONGS_EQUAL(0, p.pending);
    CHECK_EQUAL(p.received, p.delivered + p.dropped_share + p.dropped_ring);
  }
  // Handed to the kernel, the flood has its share again.
  write(flood, 3);
  CHECK_TEXT(wait_until([&] { return bridge->stats().control_received == 213 && taken(); }, std::chrono::seconds(10)),
             "the flood's next samples were not taken once its share was free");
  batch->clear(1);
  bridge->poll(1, 0, *batch);
  LONGS_EQUAL(3, batch->size());
  LONGS_EQUAL(200 - kControlShare, bridge->stats().control_dropped_share);
  bridge->stop();
}

TEST(DdsBridge, OutOfBoundsControlInputBecomesMalformedWire) {
  ControlInputMsg msg{};
  msg.version = 1;
  msg.payload_size = 241;
  std::array<uint8_t, kControlWireMax> out{};
  const size_t n = wire_of(msg, out);
  LONGS_EQUAL(1, n);
  BYTES_EQUAL(0, out[0]);  // version 0: crew refuses it as crew.malformed
}

TEST(DdsBridge, KernelThreadDoesNotAllocateOver10000TicksWithDdsAttached) {
  CHECK_TEXT(alloc::active(), "allocation counter not linked in");
  Rig rig(10'000);
  std::string err;
  auto pp = Participant::create(test_domain(), err);
  const dds_entity_t reader = pp->reader(Topic::kVehicleState, err, 1);
  const dds_entity_t w = pp->writer(Topic::kControlInput, err);
  CHECK(reader > 0 && w > 0);
  std::atomic<bool> done{false};
  std::thread panel([&] {  // a network panel publishing while the kernel runs
    ControlInputFields f;
    f.payload_size = 1;
    f.mac_size = 16;
    ControlInputMsg msg;
    while (!done.load()) {
      ++f.counter;
      to_msg(f, msg);
      (void)dds_write(w, &msg);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  // The simulated clock runs 10,000 ticks in tens of milliseconds, which can be shorter
  // than discovery on a loaded host: start the kernel once the bridge has taken a sample.
  CHECK_TEXT(wait_until([&] { return rig.bridge->stats().control_received > 0; },
                        std::chrono::seconds(10)),
             "no ControlInput matched within 10 s");
  std::atomic<bool> stop{false};
  std::thread kthread([&] { rig.k->run(stop); });
  kthread.join();
  done = true;
  panel.join();
  LONGS_EQUAL(10'000, rig.k->ticks());
  LONGS_EQUAL(0, rig.k->allocs_after_freeze().allocs);
  LONGS_EQUAL(0, rig.k->allocs_after_freeze().frees);
  CHECK(rig.k->inputs() > 0);  // ControlInput reached the kernel during the run
  rig.bridge->stop();
  CHECK(rig.bridge->stats().written[static_cast<size_t>(Topic::kVehicleState)] > 0);
  LONGS_EQUAL(1'000, rig.bridge->stats().handed_off[static_cast<size_t>(Topic::kSonarWaterfall)]);  // rows attached too
}

// Records the CPU each tick ran on, and from tick `move_at` on pins the kernel thread to
// CPU `move_to` (in arbitrate, before the bridge's emit of that tick).
class CpuProbe final : public kernel::Component {
 public:
  CpuProbe(uint64_t move_at, int move_to) : move_at_(move_at), move_to_(move_to) {}
  [[nodiscard]] std::string_view name() const noexcept override { return "cpu-probe"; }
  void arbitrate(const kernel::TickContext& ctx) noexcept override {
    if (ctx.tick == 0 || ctx.tick == move_at_) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<size_t>(ctx.tick == 0 ? 0 : move_to_), &set);
      pinned_ = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0 && pinned_;
    }
  }
  void emit(const kernel::TickContext& ctx) noexcept override {
    last_cpu = sched_getcpu();
    if (ctx.deadline_ns == 0) ++no_deadline;
  }
  int last_cpu = -1;
  uint64_t no_deadline = 0;
  [[nodiscard]] bool pinned() const noexcept { return pinned_; }

 private:
  uint64_t move_at_;
  int move_to_;
  bool pinned_ = true;
};

// A live kernel (the monotonic clock, real deadlines) with the bridge, run on its own thread
// in SCHED_FIFO 50 when permitted, as keel run's kernel thread.
struct PacedRun {
  kernel::MonotonicClock clock;
  kernel::KernelConfig kc;
  std::unique_ptr<kernel::Kernel> k;
  kernel::OwnShip own;
  std::unique_ptr<FakeVehicle> vehicle;
  std::unique_ptr<CpuProbe> probe;
  std::unique_ptr<Bridge> bridge;
  bool fifo = false;

  PacedRun(uint64_t ticks, uint64_t move_at, int move_to) {
    kc.rate_hz = 100;
    kc.max_ticks = ticks;
    k = std::make_unique<kernel::Kernel>(kc, clock);
    vehicle = std::make_unique<FakeVehicle>(own);
    probe = std::make_unique<CpuProbe>(move_at, move_to);
    DdsConfig cfg;
    cfg.domain_id = test_domain();
    Feeds feeds;
    feeds.ownship = &own;
    feeds.kernel = k.get();
    std::string err;
    bridge = Bridge::create(cfg, feeds, kc.rate_hz, err);
    if (!bridge) FAIL(err.c_str());
    k->add_component(vehicle.get());
    k->add_component(probe.get());
    k->add_component(bridge.get());
    k->freeze();
  }
  void run() {
    std::atomic<bool> stop{false};
    std::thread t([&] {
      sched_param sp{};
      sp.sched_priority = 50;
      fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
      k->run(stop);
    });
    t.join();
    bridge->stop();
  }
};

// publisher_cpu = kernel (the default): dds-pub sleeps to the kernel's next deadline on the
// kernel thread's CPU, so emit finds it asleep on the timer, not on the futex, and makes no
// FUTEX_WAKE (before: one system call every tick); every tick's VehicleState is written.
TEST(DdsBridge, PacedAtRealDeadlinesDdsPubIsReleasedByTheDeadlineNotWokenByEmit) {
  PacedRun r(100, 1'000, 0);
  r.run();
  const auto s = r.bridge->stats();
  LONGS_EQUAL(100, r.k->ticks());
  LONGS_EQUAL(0, r.probe->no_deadline);  // every tick had its wall deadline
  LONGS_EQUAL(100, s.written[static_cast<size_t>(Topic::kVehicleState)]);
  LONGS_EQUAL(0, s.ring_dropped[static_cast<size_t>(Topic::kVehicleState)]);
  CHECK(r.probe->pinned());
  LONGS_EQUAL(r.probe->last_cpu, s.pub_cpu);  // dds-pub runs on the kernel thread's CPU
  if (r.fifo) {
    // The first tick wakes it (no deadline known yet); a stray early release may fall back.
    CHECK_TEXT(s.pub_wakes <= 5, ("pub_wakes " + std::to_string(s.pub_wakes) + " of 100 ticks").c_str());
    CHECK_TEXT(s.pub_released >= 90, ("pub_released " + std::to_string(s.pub_released)).c_str());
  } else {
    std::printf("\n  (SCHED_FIFO refused: released %llu, woken %llu of 100 ticks; not checked)\n",
                static_cast<unsigned long long>(s.pub_released), static_cast<unsigned long long>(s.pub_wakes));
    CHECK(s.pub_released + s.pub_wakes >= 1);
  }
}

// dds-pub re-pins itself when the kernel thread moves: the CPU emit reports is followed.
TEST(DdsBridge, DdsPubFollowsTheKernelThreadToAnotherCpu) {
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  const int to = cpus > 1 ? 1 : 0;
  PacedRun r(60, 30, to);
  r.run();
  const auto s = r.bridge->stats();
  CHECK(r.probe->pinned());
  LONGS_EQUAL(to, r.probe->last_cpu);
  LONGS_EQUAL(to, s.pub_cpu);
  CHECK(s.pub_repins >= (to == 1 ? 2u : 1u));  // to CPU 0 at the start, then to CPU 1
  LONGS_EQUAL(60, s.written[static_cast<size_t>(Topic::kVehicleState)]);
}

// A simulated clock has no wall deadline: dds-pub is never released by a timer and falls
// back to emit's futex wake, and no sample is missed.
TEST(DdsBridge, WithASimulatedClockDdsPubFallsBackToTheWakeAndMissesNothing) {
  Rig rig;
  for (uint64_t i = 0; i < 30; ++i) {
    rig.k->run_one_tick();
    CHECK_TEXT(wait_until([&] { return rig.bridge->stats().written[0] == i + 1; }, std::chrono::seconds(10)),
               ("VehicleState of tick " + std::to_string(i) + " not written within 10 s").c_str());
  }
  rig.bridge->stop();
  const auto s = rig.bridge->stats();
  LONGS_EQUAL(30, s.written[static_cast<size_t>(Topic::kVehicleState)]);
  LONGS_EQUAL(0, s.pub_released);
  CHECK(s.pub_wakes >= 1 && s.pub_wakes <= 30);
}

TEST(DdsBridge, MasterStateIsPublishedOnChangeAndAtItsRate) {
  std::string err;
  auto pp = Participant::create(test_domain(), err);
  const dds_entity_t reader = pp->reader(Topic::kMasterState, err, 256);
  CHECK_TEXT(reader > 0, err.c_str());
  kernel::crew::MasterRing ring;
  DdsConfig cfg;
  cfg.domain_id = test_domain();
  cfg.master_state_hz = 10;  // every 5th tick at 50 Hz
  Feeds feeds;
  feeds.master = &ring;
  auto bridge = Bridge::create(cfg, feeds, 50, err);
  CHECK_TEXT(bridge != nullptr, err.c_str());
  bridge->freeze();
  kernel::crew::MasterState m;
  kernel::TickContext ctx;
  for (uint64_t t = 0; t < 20; ++t) {  // generation changes at ticks 0 and 7
    m.tick = t;
    m.t_sample_ns = static_cast<int64_t>(t) * 20'000'000;
    m.control_generation = t < 7 ? 1 : 2;
    m.controls[0] = t < 7 ? 0.0 : 10.0;
    m.holder[0] = 2;
    m.stations[1].id = 2;
    m.stations[1].last_counter = 99;
    ring.push(m);
    ctx.tick = t;
    bridge->emit(ctx);  // wakes dds-pub, which drains the master ring
    std::this_thread::sleep_for(std::chrono::milliseconds(3));  // pacing, not synchronisation
  }
  bridge->stop();  // dds-pub drains the ring before it exits
  const BridgeStats st = bridge->stats();
  const uint64_t written = st.written[static_cast<size_t>(Topic::kMasterState)];
  auto got = take_until<MasterStateMsg>(reader, written, 5.0);
  LONGS_EQUAL(written, got.size());
  LONGS_EQUAL(20, st.handed_off[static_cast<size_t>(Topic::kMasterState)]);
  std::vector<uint64_t> ticks;
  ticks.reserve(got.size());
  for (const auto& g : got) ticks.push_back(g.tick);
  if (ring.dropped() == 0) {
    // dds-pub saw every tick: ticks 0 (first), 5 (period), 7 (change), 12, 17 (period from 7).
    const std::vector<uint64_t> want{0, 5, 7, 12, 17};
    CHECK_TEXT(ticks == want, "master state publication ticks");
  } else {
    // dds-pub fell behind (load) and the ring overwrote some ticks, each counted: what was
    // published is still in order, starts with the first state dds-pub saw and includes
    // the change (it is in the last sample, which the ring always keeps).
    CHECK(!ticks.empty());
    for (size_t i = 1; i < ticks.size(); ++i) CHECK(ticks[i] > ticks[i - 1]);
    CHECK(ticks.back() >= 7);
  }
  const MasterStateMsg& last = got.back();
  DOUBLES_EQUAL(10.0, last.controls[0], 0);
  LONGS_EQUAL(2, last.holder[0]);
  LONGS_EQUAL(2, last.stations[1].id);
  LONGS_EQUAL(99, last.stations[1].last_counter);
}

TEST_GROUP(DdsQos){};

TEST(DdsQos, MasterStateLateJoinerGetsTheLastSampleAtOnce) {
  std::string err;
  auto pub = Participant::create(test_domain(), err);
  const dds_entity_t w = pub->writer(Topic::kMasterState, err);
  CHECK_TEXT(w > 0, err.c_str());
  MasterStateMsg m{};
  for (uint64_t i = 1; i <= 3; ++i) {
    m.tick = i;
    CHECK(dds_write(w, &m) == DDS_RETCODE_OK);
  }
  // A reader that joins after the last write, with nothing published after it.
  auto sub = Participant::create(test_domain(), err);
  const dds_entity_t r = sub->reader(Topic::kMasterState, err);
  const auto got = take_until<MasterStateMsg>(r, 1, 5.0);
  LONGS_EQUAL(1, got.size());
  LONGS_EQUAL(3, got[0].tick);  // keep last 1: the current state, not the history
}

TEST(DdsQos, TopicsHaveTheDocumentedQos) {
  struct Want {
    Topic t;
    dds_reliability_kind_t rel;
    dds_durability_kind_t dur;
    int32_t depth;
  };
  const Want wants[] = {
      {Topic::kVehicleState, DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, 1},
      {Topic::kMasterState, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 1},
      {Topic::kRemoteEntities, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, 1},
      {Topic::kControlInput, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, 16},
      {Topic::kHealth, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 1},
      {Topic::kSonarWaterfall, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 64},
  };
  for (const auto& want : wants) {
    dds_qos_t* q = make_qos(want.t);
    dds_reliability_kind_t rel{};
    dds_duration_t blk = 0;
    dds_durability_kind_t dur{};
    dds_history_kind_t hist{};
    int32_t depth = 0;
    CHECK(dds_qget_reliability(q, &rel, &blk));
    CHECK(dds_qget_durability(q, &dur));
    CHECK(dds_qget_history(q, &hist, &depth));
    dds_delete_qos(q);
    CHECK_TEXT(rel == want.rel, std::string(info(want.t).dds_name).c_str());
    CHECK_TEXT(dur == want.dur, std::string(info(want.t).dds_name).c_str());
    CHECK(hist == DDS_HISTORY_KEEP_LAST);
    LONGS_EQUAL(want.depth, depth);
  }
}

TEST(DdsQos, TypeNamesFollowRos2Conventions) {
  for (const auto& ti : kTopics) {
    STRCMP_EQUAL(std::string(ti.type_name).c_str(), descriptor(ti.topic)->m_typename);
    CHECK(ti.dds_name.substr(0, 8) == "rt/keel/");
  }
}

// Issue 16 item 4: the kernel thread copies a remote entity's dead-reckoning terms and
// dds-pub reckons its orientation; the published angles are bit for bit those of the
// table's own r_ecef_from_body at the same time, for every algorithm, before and after
// steps; and for a rotating algorithm they do move with time.
TEST_GROUP(DdsSamples){};

TEST(DdsSamples, RemoteOrientationReckonedOnDdsPubIsTheTablesBitForBit) {
  const dynamics::NedOrigin origin(0.64, -1.31);
  net::dis::EntityTable table(10'000, 3'600'000'000'000, origin);
  for (uint8_t a = 0; a <= 9; ++a) {
    net::dis::EntityState p;
    p.id = {1, 2, static_cast<uint16_t>(a + 1)};
    p.location_m = {1321681.23, -4932581.52, 3808464.30};
    p.velocity_mps = {1.5f, -2.25f, 0.1f};
    p.orientation = {0.5f, -0.1f, 0.05f};
    p.dr.algorithm = a;
    p.dr.accel_mps2 = {0.01f, 0.02f, 0.0f};
    p.dr.ang_vel_rps = {0.01f, 0.02f, 0.3f};
    CHECK(table.update(p, 0) == Status::kOk);
  }
  RemoteRecord r{};
  RemoteEntityMsg m{};
  double psi_moved = 0;
  for (int64_t t : {int64_t{0}, int64_t{20'000'000}, int64_t{1'020'000'000}}) {
    if (t > 0) table.step(t);
    for (size_t i = 0; i < table.size(); ++i) {
      copy_remote(table, i, t, r);
      fill_remote_entity(r, m);
      const dynamics::Euler want = dynamics::euler_from_r_ned_from_body(table.r_ecef_from_body(i));
      CHECK(std::bit_cast<uint64_t>(want.heading_rad) == std::bit_cast<uint64_t>(m.psi_rad));
      CHECK(std::bit_cast<uint64_t>(want.pitch_rad) == std::bit_cast<uint64_t>(m.theta_rad));
      CHECK(std::bit_cast<uint64_t>(want.roll_rad) == std::bit_cast<uint64_t>(m.phi_rad));
      if (table[i].dr.algorithm == 4) psi_moved = m.psi_rad;
    }
  }
  // DRM(R,V,W) turning at 0.3 rad/s about z for 1.02 s: psi moved from 0.05 by about 0.3.
  CHECK(psi_moved > 0.05 + 0.25);
}
