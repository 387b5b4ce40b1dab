// Triggered scenario orders (kernel/triggered_source.hpp) and their scenario syntax.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "kernel/triggered_source.hpp"

#include <CppUTest/TestHarness.h>

using namespace keel;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Rig {
  kernel::OwnShip own;
  std::unique_ptr<kernel::InputBatch> batch = std::make_unique<kernel::InputBatch>();
  std::unique_ptr<kernel::TriggeredSource> src;
  explicit Rig(std::vector<kernel::TriggeredSource::Entry> e) {
    src = std::make_unique<kernel::TriggeredSource>(std::move(e), own);
  }
  // Polls at t seconds; returns how many orders were pushed.
  size_t poll(double t_s) {
    batch->clear(0);
    src->poll(0, static_cast<int64_t>(t_s * 1e9), *batch);
    return batch->size();
  }
};

kernel::TriggeredSource::Entry entry(kernel::Trigger t, double v, uint8_t tag) {
  kernel::TriggeredSource::Entry e;
  e.when = t;
  e.value = v;
  e.bytes = {tag};
  return e;
}

}  // namespace

TEST_GROUP(TriggeredSource){};

// A zig-zag: +20 fires on the way out, -20 only after the swing back, heading unwrapped
// through north.
TEST(TriggeredSource, HeadingChangeFiresOnCrossingFromTheArmedSide) {
  auto a = entry(kernel::Trigger::kHeadingChangeDeg, 20, 1);
  a.after_timed = true;
  Rig r({a, entry(kernel::Trigger::kHeadingChangeDeg, -20, 2), entry(kernel::Trigger::kHeadingChangeDeg, 380, 3)});
  r.own.heading_rad = 350 * kDeg;
  CHECK_EQUAL(0u, r.poll(0));
  r.own.heading_rad = 5 * kDeg;  // +15, through north
  CHECK_EQUAL(0u, r.poll(1));
  r.own.heading_rad = 10.5 * kDeg;  // +20.5: the first fires
  CHECK_EQUAL(1u, r.poll(2));
  CHECK_EQUAL(1, (*r.batch)[0].bytes[0]);
  r.own.heading_rad = 15 * kDeg;  // still +25: -20 not reached
  CHECK_EQUAL(0u, r.poll(3));
  r.own.heading_rad = 340 * kDeg;  // -10
  CHECK_EQUAL(0u, r.poll(4));
  r.own.heading_rad = 329 * kDeg;  // -21: the second fires
  CHECK_EQUAL(1u, r.poll(5));
  CHECK_EQUAL(2, (*r.batch)[0].bytes[0]);
  // Turning right from -21 to +380: the unwrapped change passes 360 before 380.
  double h = 329;
  size_t fired = 0;
  for (int i = 0; i < 50; ++i) {
    h += 10;
    r.own.heading_rad = std::fmod(h, 360.0) * kDeg;
    fired += r.poll(6 + i);
    if (h - 350 < 380) CHECK_EQUAL(0u, fired);
  }
  CHECK_EQUAL(1u, fired);
  CHECK(r.src->exhausted());
}

// The first entry waits for its arming time (the timed order before it); after_s counts
// from the previous entry's firing.
TEST(TriggeredSource, ArmingTimeAndAfterSeconds) {
  auto a = entry(kernel::Trigger::kDepthM, 100, 1);
  a.after_timed = true;
  a.armed_at_ns = 10'000'000'000;
  Rig r({a, entry(kernel::Trigger::kAfterS, 30, 2)});
  r.own.pos_ned_m[2] = 50;
  CHECK_EQUAL(0u, r.poll(0));
  r.own.pos_ned_m[2] = 120;  // beyond 100 before it is armed: armed later on the deep side
  CHECK_EQUAL(0u, r.poll(5));
  CHECK_EQUAL(0u, r.poll(10));  // armed now, at 120 (>= 100): waits to come back up
  r.own.pos_ned_m[2] = 99;
  CHECK_EQUAL(1u, r.poll(20));
  CHECK_EQUAL(0u, r.poll(49.9));
  CHECK_EQUAL(1u, r.poll(50));
  CHECK(r.src->exhausted());
}

// An entry that presses an event carries its release: pushed in the next tick, so the field
// goes 1 -> 0 and the next press is a rising edge again. A press due while a release is
// pending (or pushed in this tick) waits for the following tick; entries without events
// are never held.
TEST(TriggeredSource, AnEventIsReleasedTheTickAfterItFiresAndTheNextPressActsAgain) {
  auto press = [](uint8_t tag, double after_s) {
    auto e = entry(kernel::Trigger::kAfterS, after_s, tag);
    e.release = {static_cast<uint8_t>(100 + tag)};
    return e;
  };
  auto a = press(1, 0);
  a.after_timed = true;
  a.armed_at_ns = 1'000'000'000;
  // 1: a press at 1 s; 2: a press due at once (after_s 0); 3: a plain order due at once;
  // 4: a press 5 s after 3.
  Rig r({a, press(2, 0), entry(kernel::Trigger::kAfterS, 0, 3), press(4, 5)});
  auto tags = [&] {
    std::vector<int> t;
    for (size_t i = 0; i < r.batch->size(); ++i) t.push_back((*r.batch)[i].bytes[0]);
    return t;
  };
  CHECK_EQUAL(0u, r.poll(0.9));
  CHECK_EQUAL(1u, r.poll(1.0));  // press 1; press 2 waits for its release
  CHECK(tags() == std::vector<int>{1});
  CHECK(!r.src->exhausted());
  CHECK_EQUAL(1u, r.poll(1.1));  // release 1 (press 2 still waits: a tick after the release)
  CHECK(tags() == std::vector<int>{101});
  CHECK_EQUAL(2u, r.poll(1.2));  // press 2, and the plain order 3 in the same tick
  CHECK(tags() == (std::vector<int>{2, 3}));
  CHECK_EQUAL(1u, r.poll(1.3));  // release 2
  CHECK(tags() == std::vector<int>{102});
  CHECK_EQUAL(0u, r.poll(6.1));  // 4 is due 5 s after 3 (fired at 1.2)
  CHECK_EQUAL(1u, r.poll(6.2));
  CHECK(tags() == std::vector<int>{4});
  CHECK(!r.src->exhausted());  // its release is still to come
  CHECK_EQUAL(1u, r.poll(6.3));
  CHECK(tags() == std::vector<int>{104});
  CHECK(r.src->exhausted());
  CHECK_EQUAL(0u, r.poll(6.4));
  LONGS_EQUAL(4, r.src->fired());
  LONGS_EQUAL(3, r.src->releases());
}

// A full batch: the release waits for room, and nothing after it jumps the queue.
TEST(TriggeredSource, AReleaseRefusedByAFullBatchIsPushedNextTick) {
  auto e = entry(kernel::Trigger::kAfterS, 0, 1);
  e.after_timed = true;
  e.release = {101};
  Rig r({e, entry(kernel::Trigger::kAfterS, 0, 2)});
  CHECK_EQUAL(2u, r.poll(0));  // press 1, and 2 (no event: not held) in the same tick
  LONGS_EQUAL(2, r.src->fired());
  r.batch->clear(0);
  while (r.batch->push(kernel::InputKind::kOrder, 9, 0, std::vector<uint8_t>{0}) == keel::Status::kOk) {
  }
  r.src->poll(0, 100'000'000, *r.batch);  // full: the release stays pending
  CHECK(!r.src->exhausted());
  CHECK_EQUAL(1u, r.poll(0.2));
  BYTES_EQUAL(101, (*r.batch)[0].bytes[0]);
  CHECK(r.src->exhausted());
}

TEST_GROUP(ScenarioTriggers){};

TEST(ScenarioTriggers, WhenOrdersAreChainedAfterTheTimedOnesInFileOrder) {
  const std::string text =
      "duration_s = 600\n"
      "[[orders]]\nt_s = 5\nrudder_deg = 20\n"
      "[[orders]]\nwhen = { heading_change_deg = 20 }\nrudder_deg = -20\n"
      "[[orders]]\nwhen = { after_s = 12.5 }\nrpm = 100\n";
  config::Diagnostics d;
  auto sc = config::load_scenario(text, "s.toml", d);
  if (!sc) std::printf("\n%s\n", d.text().c_str());
  CHECK(sc.has_value());
  if (!sc) return;
  CHECK_EQUAL(1u, sc->orders.size());
  CHECK_EQUAL(2u, sc->triggered.size());
  CHECK(sc->triggered[0].after_timed);
  DOUBLES_EQUAL(5.0, sc->triggered[0].armed_at_s, 0.0);
  CHECK(config::TriggerKind::kHeadingChangeDeg == sc->triggered[0].order.when);
  DOUBLES_EQUAL(20.0, sc->triggered[0].order.when_value, 0.0);
  CHECK(!sc->triggered[1].after_timed);
  CHECK(config::TriggerKind::kAfterS == sc->triggered[1].order.when);
}

TEST(ScenarioTriggers, BadWhenIsAnErrorNamingTheKey) {
  auto err = [](const std::string& body) {
    config::Diagnostics d;
    (void)config::load_scenario("duration_s = 600\n[[orders]]\n" + body, "s.toml", d);
    return d.text();
  };
  std::string e = err("t_s = 1\nwhen = { depth_m = 50 }\nrudder_deg = 1\n");
  CHECK(e.find("s.toml:3: orders[0].t_s: an order has t_s or when, not both") != std::string::npos);
  e = err("when = { depth_m = 50, pitch_deg = 3 }\nrudder_deg = 1\n");
  CHECK(e.find("orders[0].when: needs exactly one condition") != std::string::npos);
  e = err("when = { heading = 50 }\nrudder_deg = 1\n");
  CHECK(e.find("when.heading: unknown key") != std::string::npos);
}
