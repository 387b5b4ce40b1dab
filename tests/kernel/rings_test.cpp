// The hand-offs between the kernel thread and the I/O threads: SpscRing (FIFO, full ring
// refuses the newest), LatestRing (full ring overwrites the oldest, counted) and Mailbox
// (newest value with a generation). Single-threaded for the policies, then two threads
// for the guarantees a consumer relies on: nothing torn, order kept, every sample either
// delivered or counted. Built under SAN=thread these also prove the absence of data races.
#include <CppUTest/TestHarness.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "kernel/mailbox.hpp"
#include "kernel/spsc_ring.hpp"

using namespace keel::kernel;

namespace {

// A payload whose words must all agree: a torn copy shows as a mismatch. 264 bytes, not
// a multiple of the 8-byte word, so the tail word is exercised too.
struct Sample {
  uint64_t seq;
  std::array<uint64_t, 31> copies;
  uint8_t check;
  void fill(uint64_t s) {
    seq = s;
    copies.fill(s * 0x9E3779B97F4A7C15ULL);
    check = static_cast<uint8_t>(s);
  }
  [[nodiscard]] bool whole() const {
    for (uint64_t c : copies) {
      if (c != seq * 0x9E3779B97F4A7C15ULL) return false;
    }
    return check == static_cast<uint8_t>(seq);
  }
};

constexpr uint64_t kStress = 200'000;

}  // namespace

TEST_GROUP(SpscRing){};

TEST(SpscRing, KeepsOrderAndRefusesTheNewestWhenFull) {
  SpscRing<uint32_t, 4> r;
  for (uint32_t i = 0; i < 4; ++i) CHECK(r.push(i));
  CHECK_FALSE(r.push(99));
  LONGS_EQUAL(4, r.size());
  uint32_t v = 0;
  for (uint32_t i = 0; i < 4; ++i) {
    CHECK(r.pop(v));
    LONGS_EQUAL(i, v);
  }
  CHECK_FALSE(r.pop(v));
  CHECK(r.peek() == nullptr);
}

TEST(SpscRing, TwoThreadsDeliverEverySampleWholeAndInOrder) {
  static SpscRing<Sample, 64> r;
  std::thread producer([] {
    Sample s{};
    for (uint64_t i = 1; i <= kStress; ++i) {
      s.fill(i);
      while (!r.push(s)) std::this_thread::yield();
    }
  });
  uint64_t expect = 1;
  uint64_t torn = 0;
  Sample s{};
  while (expect <= kStress) {
    if (!r.pop(s)) continue;
    if (!s.whole()) ++torn;
    if (s.seq != expect) break;
    ++expect;
  }
  producer.join();
  LONGS_EQUAL(0, torn);
  CHECK_EQUAL(kStress + 1, expect);
}

TEST_GROUP(LatestRing){};

TEST(LatestRing, AFullRingOverwritesTheOldestAndCountsIt) {
  LatestRing<uint64_t, 8> r;
  for (uint64_t i = 0; i < 13; ++i) r.push(i);
  uint64_t v = 0;
  for (uint64_t i = 5; i < 13; ++i) {
    CHECK(r.pop(v));
    CHECK_EQUAL(i, v);
  }
  CHECK_FALSE(r.pop(v));
  CHECK_EQUAL(5u, r.dropped());
  CHECK_EQUAL(13u, r.pushed());
}

TEST(LatestRing, ConsumerRacingTheProducerSeesWholeSamplesInOrderAndCountsTheRest) {
  static LatestRing<Sample, 8> r;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    Sample s{};
    for (uint64_t i = 1; i <= kStress; ++i) {
      s.fill(i);
      r.push(s);  // never waits: the consumer is lapped often
    }
    done.store(true, std::memory_order_release);
  });
  uint64_t got = 0, last = 0, torn = 0, backwards = 0;
  Sample s{};
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    while (r.pop(s)) {
      ++got;
      if (!s.whole()) ++torn;
      if (s.seq <= last) ++backwards;
      last = s.seq;
    }
    if (finished) break;
  }
  producer.join();
  LONGS_EQUAL(0, torn);
  LONGS_EQUAL(0, backwards);
  CHECK_EQUAL(kStress, last);  // the newest sample is never lost
  CHECK_EQUAL(kStress, got + r.dropped());
}

TEST_GROUP(Mailbox){};

TEST(Mailbox, GenerationCountsWritesAndZeroMeansNeverWritten) {
  Mailbox<uint64_t> m;
  uint64_t v = 7;
  CHECK_EQUAL(0u, m.read(v));
  m.write(41);
  m.write(42);
  CHECK_EQUAL(2u, m.read(v));
  CHECK_EQUAL(42u, v);
}

TEST(Mailbox, ReaderRacingTheWriterNeverSeesATornValue) {
  static Mailbox<Sample> m;
  std::atomic<bool> done{false}, started{false};
  std::thread writer([&] {
    // Not before the reader is in its loop: on a loaded host the reader could otherwise be
    // preempted for the writer's whole run and never race it at all.
    while (!started.load(std::memory_order_acquire)) std::this_thread::yield();
    Sample s{};
    for (uint64_t i = 1; i <= kStress; ++i) {
      s.fill(i);
      m.write(s);
    }
    done.store(true, std::memory_order_release);
  });
  uint64_t reads = 0, torn = 0, stale = 0, last_gen = 0;
  Sample s{};
  started.store(true, std::memory_order_release);
  do {
    const uint64_t g = m.read(s);
    if (g == 0) continue;
    ++reads;
    if (!s.whole() || s.seq != g) ++torn;
    if (g < last_gen) ++stale;
    last_gen = g;
    // Until the last write is seen (not until `done`: a reader preempted between a read of
    // generation 0 and the check would otherwise see no write at all on a loaded host).
  } while (last_gen < kStress);
  writer.join();
  CHECK(done.load(std::memory_order_acquire));
  CHECK_EQUAL(kStress, m.read(s));
  CHECK_EQUAL(kStress, s.seq);
  CHECK(reads > 0);
  LONGS_EQUAL(0, torn);
  LONGS_EQUAL(0, stale);
}
