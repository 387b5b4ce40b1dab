// The DDS bridge: Keel's state out to DDS and network panels' ControlInput in, with every
// DDS call off the real-time thread.
//
// Contract
//  - Configure (create): participant, topics, writers and the ControlInput reader (may
//    allocate, may fail: the error names the topic and Cyclone's return code).
//  - freeze(): starts two I/O threads. "dds-pub" pops the hand-off rings and calls
//    dds_write / dds_dispose (Cyclone allocates there, which is why it is not the kernel
//    thread). "dds-sub" waits on a waitset for ControlInput samples, encodes each as raw
//    bytes (net/dds/control_wire.hpp) into an SPSC ring.
//  - emit (kernel thread, every tick, last component): copies the feeds into fixed-size
//    samples and pushes them into kernel::LatestRing rings (a full ring overwrites the
//    oldest sample and counts it), stores the kernel thread's CPU (sched_getcpu: glibc's
//    rseq area, no system call) and the next tick's wall deadline (TickContext::deadline_ns
//    + dt; 0 with a simulated clock), bumps the futex word, and makes a FUTEX_WAKE only when
//    dds-pub waits on the futex. Remote entities are copied as they are stored (their
//    orientation is dead-reckoned by dds-pub, not here).
//  - Where dds-pub runs ([dds] publisher_cpu). "kernel" (default): on the kernel thread's
//    CPU (pinned at start to [realtime] cpu when set, re-pinned whenever emit reports a new
//    CPU), below it (CFS against the kernel thread's SCHED_FIFO), timer slack 1 ns. After
//    publishing it sleeps to the kernel's next deadline (FUTEX_WAIT_BITSET, absolute
//    CLOCK_MONOTONIC, on the futex word: an emit meanwhile returns it at once, stop() wakes
//    it): one timer interrupt releases both, the FIFO kernel thread runs its tick first and
//    dds-pub finds its samples (BridgeStats::pub_released): emit makes no system call and
//    sends no inter-processor interrupt. If it finds nothing new (no deadline known, the
//    kernel on another CPU, an overrun, FIFO refused) it waits on the futex and emit wakes
//    it (pub_wakes: the fallback). The cost: dds_write's work shares the kernel's CPU (at
//    50 Hz a few per cent; at 1 kHz with many remotes a large share of it, still below the
//    kernel thread). "any": dds-pub wherever the scheduler puts it, woken by emit every
//    tick (a system call, and an IPI to another CPU): for a kernel CPU isolated from all
//    other work.
//    VehicleState every tick; KernelHealth
//    at health_hz; remote entities round-robin, remote_entities_per_tick per tick.
//    No allocation, no lock, no Cyclone call. The master state arrives in its own ring
//    from the crew arbiter; dds-pub publishes it when control_generation changes and at
//    master_state_hz (by simulated time, so the rate follows the model, not the wall).
//    Sonar waterfall rows arrive the same way, in a ring the sensors component pushes at
//    each row (SensorsComponent::add_waterfall_reader); dds-pub publishes every row.
//  - poll (kernel thread, drain phase, as a kernel::InputSource): moves received
//    ControlInput bytes into the tick's batch as kControlInput inputs, logged and then
//    decoded in the kernel thread by crew like every other input. A full batch leaves
//    the rest for the next tick.
//  - I/O statistics (written, dropped, errors) are never part of the state hash.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "kernel/component.hpp"
#include "kernel/crew/arbiter.hpp"
#include "kernel/input.hpp"
#include "kernel/kernel.hpp"
#include "kernel/ownship.hpp"
#include "kernel/sensors/sensors.hpp"
#include "net/dis/entity_table.hpp"
#include "net/dds/config.hpp"
#include "net/dds/topics.hpp"

namespace keel::net::dds {

// What the bridge publishes; each is read in the kernel thread during emit. A null feed
// is not published.
struct Feeds {
  const kernel::OwnShip* ownship = nullptr;  // written by the vehicle component each tick
  const kernel::Kernel* kernel = nullptr;    // tick statistics and refusals (health)
  const kernel::IoAlarms* io_alarms = nullptr;  // input-log failure and drops (health)
  // The crew master state: a ring the arbiter pushes every tick (Arbiter::add_master_reader);
  // dds-pub is its consumer and publishes at master_state_hz and on every change.
  kernel::crew::MasterRing* master = nullptr;
  // The DIS remote entity table (read in emit): remote_entities_per_tick entries per tick,
  // round robin; an entity missing from two whole passes is disposed by dds-pub.
  const net::dis::EntityTable* remotes = nullptr;
  // Passive sonar waterfall rows: a ring the sensors component pushes at each row
  // (SensorsComponent::add_waterfall_reader); dds-pub pops and publishes every row, keyed
  // by own_id (the own ship's DIS entity id, [dis] site/application/entity).
  kernel::sensors::WaterfallRing* waterfall = nullptr;
  net::dis::EntityId own_id{};
};

// ControlInput: the reader's history and the ring to the kernel, and each publisher's
// (DDS writer's) share of both (bridge.cpp).
inline constexpr size_t kControlRing = 1024;
inline constexpr size_t kControlPublishers = 32;  // slots; one more is shared by the rest
// Samples of one publisher admitted and not yet handed to the kernel (in the reader's
// history or the ring), at once; beyond that its samples are dropped as they arrive.
inline constexpr uint32_t kControlShare = 16;
// The reader's keep-all bound: every slot at its share fits, so no admitted sample is
// ever refused for room (a refused reliable sample waits for a resend).
inline constexpr size_t kControlReaderSamples = (kControlPublishers + 1) * kControlShare;
static_assert((kControlPublishers + 1) * kControlShare <= kControlRing,
              "every publisher at its share together still fits the ring");

struct PublisherStats {
  // received (offered to Keel's reader) = delivered + dropped_share (over its share, not
  // admitted to the reader) + dropped_ring + pending.
  uint64_t received = 0, delivered = 0, dropped_share = 0, dropped_ring = 0;
  int64_t max_latency_ns = 0;  // longest from the writer's source timestamp to dds-sub's take
  int64_t max_gap_ns = 0;      // longest between two of its samples taken (a panel's heartbeats)
  uint64_t pending = 0;        // admitted, not yet delivered (in the reader or the ring)
  uint64_t in_reader = 0;      // of pending: in the reader's history, not yet taken
};

struct BridgeStats {
  std::array<uint64_t, kTopicCount> handed_off{};   // pushed by the kernel thread
  std::array<uint64_t, kTopicCount> written{};      // dds_write calls that succeeded
  std::array<uint64_t, kTopicCount> ring_dropped{}; // overwritten before dds-pub took them
  uint64_t write_errors = 0;
  // How dds-pub was released each tick (publisher_cpu = kernel: ideally every tick released).
  uint64_t pub_wakes = 0;      // emits that woke dds-pub (a FUTEX_WAKE system call: the fallback)
  uint64_t pub_released = 0;   // dds-pub woke at the kernel's deadline and found new samples
  uint64_t pub_repins = 0;     // dds-pub moved to the CPU the kernel thread moved to
  int32_t pub_cpu = -1;        // the CPU dds-pub is pinned to now (-1: none, publisher_cpu = any)
  uint64_t control_received = 0;   // ControlInput samples offered to Keel's reader
  uint64_t control_dropped = 0;    // lost: a publisher over its share, or ring full
  uint64_t control_delivered = 0;  // handed to the kernel as kControlInput
  uint64_t control_dropped_share = 0;        // of control_dropped: a publisher over its share
  uint64_t control_publishers = 0;           // publishers (writers) seen
  uint64_t control_publishers_overflow = 0;  // of them, sharing the last slot
  std::array<PublisherStats, kControlPublishers + 1> publisher{};  // by slot
  uint64_t remote_disposed = 0;    // remote entity instances disposed (dropped by the table)
};

class Bridge final : public kernel::Component, public kernel::InputSource {
 public:
  static std::unique_ptr<Bridge> create(const DdsConfig& cfg, const Feeds& feeds, double rate_hz,
                                        std::string& error);
  ~Bridge() override;

  [[nodiscard]] std::string_view name() const noexcept override { return "dds"; }
  void freeze() override;
  void emit(const kernel::TickContext& ctx) noexcept override;
  void poll(uint64_t tick, int64_t sim_time_ns, kernel::InputBatch& batch) noexcept override;

  // Stops and joins the I/O threads (idempotent; the destructor calls it).
  void stop();
  [[nodiscard]] BridgeStats stats() const noexcept;
  [[nodiscard]] const DdsConfig& config() const noexcept;

 private:
  struct Impl;
  explicit Bridge(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace keel::net::dds
