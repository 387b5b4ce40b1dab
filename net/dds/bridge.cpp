#include "net/dds/bridge.hpp"

#include <linux/futex.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <ctime>

#include <atomic>
#include <cmath>
#include <cstring>
#include <thread>
#include <unordered_map>

#include "kernel/spsc_ring.hpp"
#include "net/dds/participant.hpp"
#include "net/dds/samples.hpp"
#include "kernel/thread_name.hpp"

namespace keel::net::dds {
namespace {

// A received ControlInput as crew wire bytes (control_wire.hpp).
struct ControlRecord {
  int64_t rx_time_ns = 0;
  uint16_t size = 0;
  uint8_t publisher = 0;  // slot in the publisher table (its share of the ring)
  std::array<uint8_t, kControlWireMax> bytes{};
};

constexpr size_t idx(Topic t) noexcept { return static_cast<size_t>(t); }

// The kernel thread -> dds-pub wake: a futex on a sequence word, woken only when dds-pub
// has said it is (about to be) asleep. Both sides use seq_cst so that of "kernel bumps the
// word, then reads waiting" and "dds-pub sets waiting, then re-reads the word" at least one
// sees the other: no wake is lost, and none is a system call while dds-pub is still busy.
// FUTEX_WAIT itself re-checks the word, so a bump between the re-read and the wait returns.
long futex(std::atomic<uint32_t>& word, int op, uint32_t val, const timespec* timeout) noexcept {
  static_assert(sizeof(std::atomic<uint32_t>) == sizeof(uint32_t));
  return ::syscall(SYS_futex, reinterpret_cast<uint32_t*>(&word), op, val, timeout, nullptr, 0);
}

// dds-pub's release: waits on the same word until an absolute CLOCK_MONOTONIC time (the
// kernel's next deadline). Returns at once when the word is no longer `val` (an emit came
// meanwhile), at the deadline, or when stop() wakes it.
void futex_wait_until(std::atomic<uint32_t>& word, uint32_t val, int64_t deadline_ns) noexcept {
  timespec at{};
  at.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  at.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  (void)::syscall(SYS_futex, reinterpret_cast<uint32_t*>(&word), FUTEX_WAIT_BITSET_PRIVATE, val, &at,
                  nullptr, FUTEX_BITSET_MATCH_ANY);
}

bool pin_to(int cpu) noexcept {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<size_t>(cpu), &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

uint64_t period_ticks(double hz, double rate_hz) noexcept {
  if (hz <= 0.0) return 0;
  const double p = std::floor(rate_hz / hz);
  return p < 1.0 ? 1 : static_cast<uint64_t>(p);
}

}  // namespace

struct Bridge::Impl {
  DdsConfig cfg;
  Feeds feeds;
  int64_t master_period_ns = 0;  // 0: on change only
  int64_t dt_ns = 0;
  bool master_sent = false;
  uint64_t master_generation = 0;
  int64_t master_last_ns = 0;
  uint64_t health_period = 0;
  std::unique_ptr<Participant> pp;
  std::array<dds_entity_t, kTopicCount> writers{};
  dds_entity_t control_reader = 0;
  dds_entity_t waitset = 0;
  dds_entity_t guard = 0;
  // Written by emit, read by dds-pub (one cache line): the futex word, the kernel's next
  // wall deadline (0: none known) and the CPU the kernel thread ran its emit on.
  alignas(64) std::atomic<uint32_t> wake_seq{0};   // futex word: bumped by each emit
  std::atomic<int32_t> kernel_cpu{-1};
  std::atomic<int64_t> next_deadline_ns{0};
  alignas(64) std::atomic<uint32_t> pub_waiting{0};  // dds-pub is (about to be) in FUTEX_WAIT
  std::atomic<uint64_t> wake_calls{0};              // FUTEX_WAKE system calls made by emit
  std::atomic<uint64_t> pub_released{0};  // dds-pub woke at the deadline and found the tick's samples
  std::atomic<uint64_t> pub_repins{0};    // dds-pub moved to the kernel thread's new CPU
  std::atomic<int32_t> pub_cpu{-1};       // the CPU dds-pub is pinned to (-1: not pinned)
  int32_t emit_cpu = -1;                  // kernel thread: the CPU last stored in kernel_cpu

  // Kernel thread -> dds-pub.
  kernel::LatestRing<VehicleStateMsg, 8> vehicle_ring;
  kernel::LatestRing<RemoteRecord, 1024> remote_ring;
  // Kernel thread: round-robin position in the remote entity table.
  size_t remote_next = 0;
  uint64_t remote_pass = 0;
  bool remote_marker_sent = false;  // for an empty table: one marker, not one per tick
  RemoteRecord remote_scratch{};
  // dds-pub: the pass in which each published instance was last seen (key -> pass).
  std::unordered_map<uint64_t, uint64_t> remote_seen;
  RemoteEntityMsg remote_msg{};
  std::atomic<uint64_t> remote_disposed{0};
  kernel::LatestRing<KernelHealthMsg, 4> health_ring;
  // dds-sub -> kernel thread.
  kernel::SpscRing<ControlRecord, kControlRing> control_ring;
  // Per-publisher share (issue 15 item 6): a slot per DDS publication (writer GUID, as
  // the sample info's publication handle), and at most kControlShare of its samples
  // between Cyclone and the kernel at once: in the reader's history not yet taken, or in
  // control_ring. Cyclone asks admit() before a sample enters the reader's history; a
  // publisher at its share has the sample dropped there (for a reliable writer:
  // acknowledged, not resent) and counted on its slot (dropped_share). So a flood never
  // fills the history, dds-sub only ever takes what the kernel will get, and another
  // writer's sample is stored the moment it arrives: never refused for want of room and
  // left to a resend, which is what made a real panel's heartbeats up to a second late
  // under a flood when one keep-all history served every writer.
  // Slots are taken in admit() (a Cyclone thread, serialised by the reader's lock) and
  // looked up by dds-sub. in_reader: raised by admit(), lowered by dds-sub (after it has
  // raised in_ring, so the sum never dips); in_ring: lowered by the kernel thread. More
  // publishers than slots share the last slot (counted as publishers_overflow).
  struct PublisherSlot {
    std::atomic<uint64_t> handle{0};  // written by admit() only; 0: free
    int64_t last_seen_ns = 0;         // admit() only
    std::atomic<uint32_t> in_reader{0};
    std::atomic<uint32_t> in_ring{0};
    // received (offered to the reader) = delivered + dropped_share + dropped_ring + pending
    std::atomic<uint64_t> received{0}, delivered{0}, dropped_share{0}, dropped_ring{0};
    std::atomic<int64_t> max_latency_ns{0};  // written (source timestamp) to taken, same host
    int64_t last_taken_ns = 0;                 // dds-sub only
    std::atomic<int64_t> max_gap_ns{0};        // longest between two of its samples taken
  };
  std::array<PublisherSlot, kControlPublishers + 1> publishers{};
  std::atomic<uint64_t> control_dropped_share{0};
  std::atomic<uint64_t> publishers_seen{0};
  std::atomic<uint64_t> publishers_overflow{0};

  // dds-pub scratch.
  kernel::crew::MasterState master_scratch{};
  MasterStateMsg master_msg{};
  kernel::sensors::WaterfallRow waterfall_scratch{};
  SonarWaterfallMsg waterfall_msg{};
  // Kernel-thread scratch (no stack-size surprises in the RT thread).
  VehicleStateMsg vs_scratch{};
  KernelHealthMsg health_scratch{};
  std::array<uint64_t, kTopicCount> handed_off{};

  std::array<std::atomic<uint64_t>, kTopicCount> written{};
  std::atomic<uint64_t> write_errors{0};
  std::atomic<uint64_t> control_received{0};
  std::atomic<uint64_t> control_dropped{0};
  std::atomic<uint64_t> control_delivered{0};

  std::atomic<bool> stop{false};
  std::thread pub_thread;
  std::thread sub_thread;
  bool started = false;

  ~Impl() {
    // The participant first: its reader's admit() (a Cyclone thread) uses the slots below.
    pp.reset();
  }

  [[nodiscard]] uint64_t ring_dropped_total() const noexcept {
    return vehicle_ring.dropped() + (feeds.master ? feeds.master->dropped() : 0) +
           remote_ring.dropped() + health_ring.dropped() + (feeds.waterfall ? feeds.waterfall->dropped() : 0);
  }
  [[nodiscard]] uint64_t written_total() const noexcept {
    uint64_t n = 0;
    for (const auto& w : written) n += w.load(std::memory_order_relaxed);
    return n;
  }

  void count_write(Topic t, dds_return_t rc) noexcept {
    if (rc == DDS_RETCODE_OK) {
      written[idx(t)].fetch_add(1, std::memory_order_relaxed);
    } else {
      write_errors.fetch_add(1, std::memory_order_relaxed);
    }
  }

  void drain_rings() noexcept {
    VehicleStateMsg vs;
    while (vehicle_ring.pop(vs)) count_write(Topic::kVehicleState, dds_write(writers[idx(Topic::kVehicleState)], &vs));
    if (feeds.master != nullptr) {
      while (feeds.master->pop(master_scratch)) {
        const bool changed = !master_sent || master_scratch.control_generation != master_generation;
        const bool due = master_period_ns > 0 &&
                         master_scratch.t_sample_ns - master_last_ns >= master_period_ns - dt_ns / 2;
        if (!changed && !due) continue;
        fill_master_state(master_scratch, master_msg);
        count_write(Topic::kMasterState, dds_write(writers[idx(Topic::kMasterState)], &master_msg));
        master_sent = true;
        master_generation = master_scratch.control_generation;
        master_last_ns = master_scratch.t_sample_ns;
      }
    }
    RemoteRecord rr;
    while (remote_ring.pop(rr)) {
      if (rr.end_of_pass) {
        dispose_unseen(rr.pass);
        continue;
      }
      fill_remote_entity(rr, remote_msg);
      count_write(Topic::kRemoteEntities, dds_write(writers[idx(Topic::kRemoteEntities)], &remote_msg));
      remote_seen[key_of(rr.site, rr.application, rr.entity)] = rr.pass;
    }
    if (feeds.waterfall != nullptr) {
      while (feeds.waterfall->pop(waterfall_scratch)) {
        fill_sonar_waterfall(waterfall_scratch, feeds.own_id, waterfall_msg);
        count_write(Topic::kSonarWaterfall, dds_write(writers[idx(Topic::kSonarWaterfall)], &waterfall_msg));
      }
    }
    KernelHealthMsg kh;
    while (health_ring.pop(kh)) count_write(Topic::kHealth, dds_write(writers[idx(Topic::kHealth)], &kh));
  }

  static uint64_t key_of(uint16_t site, uint16_t app, uint16_t entity) noexcept {
    return (uint64_t{site} << 32) | (uint64_t{app} << 16) | entity;
  }

  // An instance not seen in pass `ended` nor the one before is gone from the table (two
  // passes, because the table moves its last entry into a dropped entry's hole, so one pass
  // can miss an entity that is still there).
  void dispose_unseen(uint64_t ended) noexcept {
    for (auto it = remote_seen.begin(); it != remote_seen.end();) {
      if (it->second + 1 < ended) {
        RemoteEntityMsg k{};
        k.site = static_cast<uint16_t>(it->first >> 32);
        k.application = static_cast<uint16_t>((it->first >> 16) & 0xffffU);
        k.entity = static_cast<uint16_t>(it->first & 0xffffU);
        const dds_entity_t w = writers[idx(Topic::kRemoteEntities)];
        if (dds_dispose(w, &k) != DDS_RETCODE_OK) write_errors.fetch_add(1, std::memory_order_relaxed);
        (void)dds_unregister_instance(w, &k);
        remote_disposed.fetch_add(1, std::memory_order_relaxed);
        it = remote_seen.erase(it);
      } else {
        ++it;
      }
    }
  }

  // dds-pub. publisher_cpu = kernel: on the kernel thread's CPU (re-pinned when emit reports
  // another), sleeping to the kernel's next deadline: the timer interrupt that releases the
  // kernel thread releases dds-pub too, and the SCHED_FIFO kernel thread runs its tick first,
  // so dds-pub finds that tick's samples without a wake from emit. When it finds nothing new
  // (no deadline known, the kernel on another CPU, an overrun, FIFO refused), and always with
  // publisher_cpu = any, it waits on the futex with pub_waiting set and emit wakes it.
  void pub_loop() noexcept {
    const timespec timeout{0, 200'000'000};  // re-checks stop
    const bool follow = cfg.publisher_cpu == PublisherCpu::kKernel;
    if (follow) {
      (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // expire with the kernel's timer
      if (cfg.kernel_cpu >= 0 && pin_to(cfg.kernel_cpu)) pub_cpu.store(cfg.kernel_cpu, std::memory_order_relaxed);
    }
    uint32_t seen = wake_seq.load(std::memory_order_seq_cst);
    int32_t tried = cfg.kernel_cpu;  // the last CPU asked for (a refusal is not retried every tick)
    while (!stop.load(std::memory_order_acquire)) {
      drain_rings();  // every sample up to `seen` at least
      int64_t next = 0;
      if (follow) {
        const int32_t cpu = kernel_cpu.load(std::memory_order_relaxed);
        if (cpu >= 0 && cpu != tried) {
          tried = cpu;
          if (pin_to(cpu)) {  // refused (outside this process's CPU set): stays where it is
            pub_cpu.store(cpu, std::memory_order_relaxed);
            pub_repins.fetch_add(1, std::memory_order_relaxed);
          }
        }
        next = next_deadline_ns.load(std::memory_order_relaxed);
      }
      if (next > 0) {
        futex_wait_until(wake_seq, seen, next);
        uint32_t now = wake_seq.load(std::memory_order_seq_cst);
        if (now == seen) {
          // Released before the tick: the kernel thread is not SCHED_FIFO (both threads
          // woke on the same timer and this one ran first), or it is elsewhere. Let it run
          // its tick on this CPU first; with nothing else runnable here this returns at once.
          (void)sched_yield();
          now = wake_seq.load(std::memory_order_seq_cst);
        }
        if (now != seen) {
          pub_released.fetch_add(1, std::memory_order_relaxed);
          seen = now;
          continue;
        }
      }
      pub_waiting.store(1, std::memory_order_seq_cst);
      if (wake_seq.load(std::memory_order_seq_cst) == seen && !stop.load(std::memory_order_acquire)) {
        (void)futex(wake_seq, FUTEX_WAIT_PRIVATE, seen, &timeout);  // EAGAIN: bumped meanwhile
      }
      pub_waiting.store(0, std::memory_order_relaxed);
      seen = wake_seq.load(std::memory_order_seq_cst);
    }
    drain_rings();
  }

  // Kernel thread, end of emit: a system call only when dds-pub waits on the futex (not
  // while it sleeps to the deadline, nor while it is still publishing). The CPU (sched_getcpu
  // reads the rseq area here, no system call) and the next deadline are published first.
  void wake_pub(const kernel::TickContext& ctx) noexcept {
    if (cfg.publisher_cpu == PublisherCpu::kKernel) {
      const int32_t cpu = sched_getcpu();
      if (cpu != emit_cpu) {
        emit_cpu = cpu;
        kernel_cpu.store(cpu, std::memory_order_relaxed);
      }
      next_deadline_ns.store(ctx.deadline_ns != 0 ? ctx.deadline_ns + ctx.dt_ns : 0, std::memory_order_relaxed);
    }
    wake_seq.fetch_add(1, std::memory_order_seq_cst);
    if (pub_waiting.load(std::memory_order_seq_cst) != 0) {
      wake_calls.fetch_add(1, std::memory_order_relaxed);
      (void)futex(wake_seq, FUTEX_WAKE_PRIVATE, 1, nullptr);
    }
  }

  // admit(): the slot of a publication handle. A new publisher takes a free slot, else
  // the least recently seen slot with nothing in the history or the ring and silent for
  // kSlotIdle_ns (panels come and go over a long run), else it shares the overflow slot.
  size_t claim_slot(uint64_t handle, int64_t now_ns) noexcept {
    constexpr int64_t kSlotIdle_ns = 5'000'000'000;
    size_t reuse = kControlPublishers;
    for (size_t k = 0; k < kControlPublishers; ++k) {
      PublisherSlot& ps = publishers[k];
      const uint64_t h = ps.handle.load(std::memory_order_relaxed);
      if (h == handle) {
        ps.last_seen_ns = now_ns;
        return k;
      }
      const bool idle = h == 0 || (ps.in_reader.load(std::memory_order_acquire) == 0 &&
                                   ps.in_ring.load(std::memory_order_acquire) == 0 &&
                                   now_ns - ps.last_seen_ns > kSlotIdle_ns);
      if (idle && (reuse == kControlPublishers || h == 0 ||
                   (publishers[reuse].handle.load(std::memory_order_relaxed) != 0 &&
                    ps.last_seen_ns < publishers[reuse].last_seen_ns))) {
        reuse = k;
      }
    }
    publishers_seen.fetch_add(1, std::memory_order_relaxed);
    if (reuse == kControlPublishers) {
      publishers_overflow.fetch_add(1, std::memory_order_relaxed);
      return kControlPublishers;
    }
    publishers[reuse].last_seen_ns = now_ns;
    publishers[reuse].handle.store(handle, std::memory_order_release);
    return reuse;
  }

  // dds-sub: the slot admit() gave a sample's publisher (still its own: a slot with
  // samples in the history is never reused).
  size_t slot_of(uint64_t handle) const noexcept {
    for (size_t k = 0; k < kControlPublishers; ++k) {
      if (publishers[k].handle.load(std::memory_order_acquire) == handle) return k;
    }
    return kControlPublishers;
  }

  static bool admit(const dds_sample_info_t* info, void* arg) noexcept {
    Impl& m = *static_cast<Impl*>(arg);
    PublisherSlot& ps = m.publishers[m.claim_slot(info->publication_handle, dds_time())];
    m.control_received.fetch_add(1, std::memory_order_relaxed);
    ps.received.fetch_add(1, std::memory_order_relaxed);
    if (ps.in_reader.load(std::memory_order_acquire) + ps.in_ring.load(std::memory_order_acquire) >= kControlShare) {
      ps.dropped_share.fetch_add(1, std::memory_order_relaxed);
      m.control_dropped_share.fetch_add(1, std::memory_order_relaxed);
      m.control_dropped.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    ps.in_reader.fetch_add(1, std::memory_order_acq_rel);
    return true;
  }

  void sub_loop() noexcept {
    constexpr int32_t kBatch = 16;
    std::array<ControlInputMsg, kBatch> samples{};
    std::array<void*, kBatch> ptrs{};
    for (int32_t i = 0; i < kBatch; ++i) ptrs[static_cast<size_t>(i)] = &samples[static_cast<size_t>(i)];
    std::array<dds_sample_info_t, kBatch> infos{};
    while (!stop.load(std::memory_order_acquire)) {
      (void)dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(200));
      for (;;) {
        const dds_return_t n = dds_take(control_reader, ptrs.data(), infos.data(), kBatch, kBatch);
        if (n <= 0) break;
        for (int32_t i = 0; i < n; ++i) {
          if (!infos[static_cast<size_t>(i)].valid_data) continue;  // never admitted
          ControlRecord rec;
          rec.rx_time_ns = dds_time();
          const size_t slot = slot_of(infos[static_cast<size_t>(i)].publication_handle);
          PublisherSlot& ps = publishers[slot];
          const int64_t latency = rec.rx_time_ns - infos[static_cast<size_t>(i)].source_timestamp;
          if (latency > ps.max_latency_ns.load(std::memory_order_relaxed)) {
            ps.max_latency_ns.store(latency, std::memory_order_relaxed);
          }
          if (ps.last_taken_ns != 0 && rec.rx_time_ns - ps.last_taken_ns > ps.max_gap_ns.load(std::memory_order_relaxed)) {
            ps.max_gap_ns.store(rec.rx_time_ns - ps.last_taken_ns, std::memory_order_relaxed);
          }
          ps.last_taken_ns = rec.rx_time_ns;
          rec.publisher = static_cast<uint8_t>(slot);
          rec.size = static_cast<uint16_t>(wire_of(samples[static_cast<size_t>(i)], rec.bytes));
          ps.in_ring.fetch_add(1, std::memory_order_acq_rel);  // before in_reader goes down
          if (!control_ring.push(rec)) {  // cannot happen: every share together fits
            ps.in_ring.fetch_sub(1, std::memory_order_acq_rel);
            ps.dropped_ring.fetch_add(1, std::memory_order_relaxed);
            control_dropped.fetch_add(1, std::memory_order_relaxed);
          }
          ps.in_reader.fetch_sub(1, std::memory_order_acq_rel);
        }
      }
    }
  }
};

Bridge::Bridge(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Bridge::~Bridge() { stop(); }

std::unique_ptr<Bridge> Bridge::create(const DdsConfig& cfg, const Feeds& feeds, double rate_hz,
                                       std::string& error) {
  auto impl = std::make_unique<Impl>();
  impl->cfg = cfg;
  impl->feeds = feeds;
  impl->dt_ns = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  impl->master_period_ns =
      cfg.master_state_hz > 0 ? static_cast<int64_t>(std::llround(1e9 / cfg.master_state_hz)) : 0;
  impl->health_period = period_ticks(cfg.health_hz, rate_hz);
  impl->pp = Participant::create(cfg.domain_id, error);
  if (!impl->pp) return nullptr;
  for (const Topic t : {Topic::kVehicleState, Topic::kMasterState, Topic::kRemoteEntities,
                        Topic::kHealth}) {
    impl->writers[idx(t)] = impl->pp->writer(t, error);
    if (impl->writers[idx(t)] == 0) return nullptr;
  }
  if (feeds.waterfall != nullptr) {
    impl->writers[idx(Topic::kSonarWaterfall)] = impl->pp->writer(Topic::kSonarWaterfall, error);
    if (impl->writers[idx(Topic::kSonarWaterfall)] == 0) return nullptr;
  }
  // Keep all, bounded, and each publisher at most kControlShare samples of it (admit):
  // issue 15 item 6. With keep-last 16 the reader's one history was shared by every
  // writer, so a flood overwrote a panel's heartbeats before dds-sub took them; with keep
  // all alone a flood kept it full and a panel's samples waited for room and a resend.
  Impl* const self = impl.get();
  impl->control_reader = impl->pp->admitting_reader(
      Topic::kControlInput, error, -static_cast<int32_t>(kControlReaderSamples), &Impl::admit, self);
  if (impl->control_reader == 0) return nullptr;
  const dds_entity_t pp = impl->pp->handle();
  impl->waitset = dds_create_waitset(pp);
  const dds_entity_t rc = dds_create_readcondition(impl->control_reader, DDS_ANY_STATE);
  impl->guard = dds_create_guardcondition(pp);
  if (impl->waitset < 0 || rc < 0 || impl->guard < 0 ||
      dds_waitset_attach(impl->waitset, rc, impl->control_reader) != DDS_RETCODE_OK ||
      dds_waitset_attach(impl->waitset, impl->guard, 0) != DDS_RETCODE_OK) {
    error = "dds: cannot set up the waitset for rt/keel/control_input";
    return nullptr;
  }
  return std::unique_ptr<Bridge>(new Bridge(std::move(impl)));
}

void Bridge::freeze() {
  if (impl_->started) return;
  impl_->started = true;
  impl_->pub_thread = std::thread([this] {
    kernel::name_this_thread("keel-dds-pub");
    impl_->pub_loop();
  });
  impl_->sub_thread = std::thread([this] {
    kernel::name_this_thread("keel-dds-sub");
    impl_->sub_loop();
  });
}

void Bridge::stop() {
  if (!impl_ || !impl_->started) return;
  impl_->started = false;
  impl_->stop.store(true, std::memory_order_release);
  impl_->wake_seq.fetch_add(1, std::memory_order_seq_cst);
  (void)futex(impl_->wake_seq, FUTEX_WAKE_PRIVATE, 1, nullptr);
  (void)dds_set_guardcondition(impl_->guard, true);
  impl_->pub_thread.join();
  impl_->sub_thread.join();
}

void Bridge::emit(const kernel::TickContext& ctx) noexcept {
  Impl& m = *impl_;
  if (m.feeds.ownship != nullptr) {
    fill_vehicle_state(*m.feeds.ownship, ctx.tick, m.vs_scratch);
    m.vehicle_ring.push(m.vs_scratch);
    ++m.handed_off[idx(Topic::kVehicleState)];
  }
  if (m.feeds.remotes != nullptr) {
    const net::dis::EntityTable& table = *m.feeds.remotes;
    const size_t n = table.size();
    if (n == 0) {
      if (!m.remote_marker_sent) {  // the table emptied: every instance goes
        m.remote_pass += 2;           // (unseen for two passes)
        m.remote_scratch.end_of_pass = true;
        m.remote_scratch.pass = m.remote_pass;
        m.remote_ring.push(m.remote_scratch);
        m.remote_marker_sent = true;
      }
      m.remote_next = 0;
    } else {
      m.remote_marker_sent = false;
      for (uint32_t k = 0; k < m.cfg.remote_entities_per_tick; ++k) {
        if (m.remote_next >= n) {  // a pass is complete
          m.remote_scratch.end_of_pass = true;
          m.remote_scratch.pass = m.remote_pass++;
          m.remote_ring.push(m.remote_scratch);
          m.remote_next = 0;
          if (k >= n) break;  // small table: each entity at most once per tick
        }
        copy_remote(table, m.remote_next++, ctx.sim_time_ns + ctx.dt_ns, m.remote_scratch);
        m.remote_scratch.pass = m.remote_pass;
        m.remote_ring.push(m.remote_scratch);
        ++m.handed_off[idx(Topic::kRemoteEntities)];
      }
    }
  }
  if (m.feeds.kernel != nullptr && m.health_period != 0 && ctx.tick % m.health_period == 0) {
    IoCounters io;
    io.written = m.written_total();
    io.ring_dropped = m.ring_dropped_total();
    io.write_errors = m.write_errors.load(std::memory_order_relaxed);
    io.control_received = m.control_received.load(std::memory_order_relaxed);
    io.control_dropped = m.control_dropped.load(std::memory_order_relaxed);
    if (m.feeds.io_alarms != nullptr) {
      io.log_write_failed = m.feeds.io_alarms->has(kernel::kIoAlarmLogWrite);
      io.log_dropped_records = m.feeds.io_alarms->log_dropped_records.load(std::memory_order_relaxed);
    }
    fill_health(*m.feeds.kernel, ctx, io, m.health_scratch);
    m.health_ring.push(m.health_scratch);
    ++m.handed_off[idx(Topic::kHealth)];
  }
  m.wake_pub(ctx);
}

void Bridge::poll(uint64_t /*tick*/, int64_t /*sim_time_ns*/, kernel::InputBatch& batch) noexcept {
  Impl& m = *impl_;
  while (const ControlRecord* r = m.control_ring.peek()) {
    const auto st = batch.push(kernel::InputKind::kControlInput, 0, r->rx_time_ns,
                               std::span<const uint8_t>(r->bytes.data(), r->size));
    if (st == Status::kFull) break;  // next tick
    Impl::PublisherSlot& ps = m.publishers[r->publisher];
    m.control_ring.drop_front();
    ps.in_ring.fetch_sub(1, std::memory_order_acq_rel);
    if (st == Status::kOk) {
      m.control_delivered.fetch_add(1, std::memory_order_relaxed);
      ps.delivered.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

BridgeStats Bridge::stats() const noexcept {
  const Impl& m = *impl_;
  BridgeStats s;
  s.handed_off = m.handed_off;
  for (size_t t = 0; t < kTopicCount; ++t) s.written[t] = m.written[t].load(std::memory_order_relaxed);
  s.ring_dropped[idx(Topic::kVehicleState)] = m.vehicle_ring.dropped();
  if (m.feeds.master != nullptr) {
    s.handed_off[idx(Topic::kMasterState)] = m.feeds.master->pushed();
    s.ring_dropped[idx(Topic::kMasterState)] = m.feeds.master->dropped();
  }
  s.ring_dropped[idx(Topic::kRemoteEntities)] = m.remote_ring.dropped();
  s.ring_dropped[idx(Topic::kHealth)] = m.health_ring.dropped();
  if (m.feeds.waterfall != nullptr) {
    s.handed_off[idx(Topic::kSonarWaterfall)] = m.feeds.waterfall->pushed();
    s.ring_dropped[idx(Topic::kSonarWaterfall)] = m.feeds.waterfall->dropped();
  }
  s.write_errors = m.write_errors.load(std::memory_order_relaxed);
  s.pub_wakes = m.wake_calls.load(std::memory_order_relaxed);
  s.pub_released = m.pub_released.load(std::memory_order_relaxed);
  s.pub_repins = m.pub_repins.load(std::memory_order_relaxed);
  s.pub_cpu = m.pub_cpu.load(std::memory_order_relaxed);
  s.control_received = m.control_received.load(std::memory_order_relaxed);
  s.control_dropped = m.control_dropped.load(std::memory_order_relaxed);
  s.control_delivered = m.control_delivered.load(std::memory_order_relaxed);
  s.control_dropped_share = m.control_dropped_share.load(std::memory_order_relaxed);
  s.control_publishers = m.publishers_seen.load(std::memory_order_relaxed);
  s.control_publishers_overflow = m.publishers_overflow.load(std::memory_order_relaxed);
  for (size_t k = 0; k <= kControlPublishers; ++k) {
    const Impl::PublisherSlot& ps = m.publishers[k];
    PublisherStats& o = s.publisher[k];
    o.received = ps.received.load(std::memory_order_relaxed);
    o.delivered = ps.delivered.load(std::memory_order_relaxed);
    o.dropped_share = ps.dropped_share.load(std::memory_order_relaxed);
    o.dropped_ring = ps.dropped_ring.load(std::memory_order_relaxed);
    o.max_latency_ns = ps.max_latency_ns.load(std::memory_order_relaxed);
    o.max_gap_ns = ps.max_gap_ns.load(std::memory_order_relaxed);
    o.in_reader = ps.in_reader.load(std::memory_order_relaxed);
    o.pending = o.in_reader + ps.in_ring.load(std::memory_order_relaxed);
  }
  s.remote_disposed = m.remote_disposed.load(std::memory_order_relaxed);
  return s;
}

const DdsConfig& Bridge::config() const noexcept { return impl_->cfg; }

}  // namespace keel::net::dds
