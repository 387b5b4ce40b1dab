// The fixed-step loop.
//
// Contract
//  - Tick k's deadline lies on a fixed grid t0 + slot·dt (absolute deadlines; the clock
//    sleeps to them with TIMER_ABSTIME, never by accumulating relative sleeps).
//  - Every tick runs drain -> arbitrate -> actuate -> step -> emit over the components in
//    topology order, then updates the chained state hash.
//  - Rate 10..1000 Hz (default 50). Simulated time advances by exactly dt per tick that is
//    not frozen, so results never depend on the wall clock.
//
// Overrun policy (docs/decisions/001-overrun-policy.md)
//  - A tick that ends after the next tick's deadline is an overrun (counted).
//  - The next tick then starts at once, late (its lateness is recorded): short stalls are
//    caught up and the grid does not drift.
//  - At most max_catchup_ticks ticks run back to back like this. If the kernel is still
//    behind after that, the missed grid slots are skipped (counted in skipped_slots) and the
//    loop resumes at the next slot boundary: no unbounded catch-up burst. Skipped slots are
//    the only way simulated time falls behind wall time, and they are always reported.
//
// Run phase: after freeze() the kernel thread never allocates, frees, blocks (except in the
// clock's deadline sleep) or formats text; allocs_after_freeze in the summary proves it.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kernel/alloc_counter.hpp"
#include "kernel/clock.hpp"
#include "kernel/component.hpp"
#include "kernel/input.hpp"
#include "kernel/mailbox.hpp"
#include "kernel/rejections.hpp"
#include "kernel/tick_stats.hpp"

namespace keel::kernel {

struct KernelConfig {
  double rate_hz = 50.0;
  uint32_t max_catchup_ticks = 3;
  uint64_t max_ticks = 0;              // 0: until stopped
  bool stop_when_sources_exhausted = false;  // batch and replay: end with the scenario/log
  int64_t max_sim_time_ns = 0;         // 0: no limit; else stop once simulated time reaches it
                                       // (frozen ticks do not advance it: --duration)
};

// Empty when valid; otherwise what is wrong.
std::optional<std::string> validate(const KernelConfig& cfg);

// Receives each tick's inputs and state hash (the input log writer, the replay verifier).
class TickRecorder {
 public:
  virtual ~TickRecorder() = default;
  virtual void on_inputs(const InputBatch& batch) noexcept = 0;
  virtual void on_tick_end(uint64_t tick, int64_t sim_time_ns, uint64_t state_hash) noexcept = 0;
};

// What the status line shows, published every tick through a Mailbox.
struct StatusSnapshot {
  uint64_t tick = 0;
  int64_t sim_time_ns = 0;
  uint64_t overruns = 0;
  uint64_t skipped_slots = 0;
  int64_t max_lateness_ns = 0;
  uint64_t inputs = 0;
  uint64_t rejected = 0;
  bool frozen = false;
  StatusFigures figures;
};

class Kernel final : public KernelControl {
 public:
  Kernel(const KernelConfig& cfg, Clock& clock);

  // Configure phase.
  void add_source(InputSource* source);
  void add_component(Component* component);
  void add_recorder(TickRecorder* recorder);
  Rejections& rejections() noexcept { return rejections_; }
  [[nodiscard]] const Rejections& rejections() const noexcept { return rejections_; }
  // Calls every component's freeze(). After this nothing may be added.
  void freeze();

  // Run phase: runs ticks on the calling thread (it becomes the kernel thread) until
  // `stop` is set, max_ticks or max_sim_time_ns is reached, a component requests a stop,
  // or (batch/replay) every source is exhausted.
  void run(const std::atomic<bool>& stop) noexcept;
  // Runs exactly one tick now, with no deadline handling (unit tests of components).
  // Its allocations count in allocs_after_freeze() like run()'s.
  void run_one_tick() noexcept;

  // Results (read after run() returns, or from the kernel thread).
  [[nodiscard]] const TickStats& stats() const noexcept { return stats_; }
  [[nodiscard]] uint64_t state_hash() const noexcept { return state_hash_; }
  [[nodiscard]] uint64_t ticks() const noexcept { return stats_.ticks; }
  [[nodiscard]] int64_t sim_time_ns() const noexcept { return sim_time_ns_; }
  [[nodiscard]] uint64_t inputs() const noexcept { return inputs_; }
  [[nodiscard]] bool frozen() const noexcept { return frozen_; }
  [[nodiscard]] double rate_hz() const noexcept { return cfg_.rate_hz; }
  [[nodiscard]] int64_t dt_ns() const noexcept { return dt_ns_; }
  [[nodiscard]] alloc::Counts allocs_after_freeze() const noexcept { return allocs_after_freeze_; }
  // The kernel thread's CPU time over run() (two reads of the thread CPU clock per run):
  // ticks, sleeps and wake-ups included.
  [[nodiscard]] int64_t run_cpu_ns() const noexcept { return run_cpu_ns_; }
  [[nodiscard]] const Mailbox<StatusSnapshot>& status() const noexcept { return status_; }
  // True once run() has returned (set by the kernel thread; read by any thread).
  [[nodiscard]] bool stopped() const noexcept { return stopped_.load(std::memory_order_acquire); }

  // KernelControl: take effect at the next tick boundary.
  void request_freeze(bool frozen) noexcept override { freeze_request_ = frozen ? 1 : 0; }
  void request_stop() noexcept override { stop_requested_ = true; }

 private:
  void tick_once() noexcept;
  [[nodiscard]] bool finished() const noexcept;

  KernelConfig cfg_;
  Clock& clock_;
  int64_t dt_ns_;
  std::vector<InputSource*> sources_;
  std::vector<Component*> components_;
  std::vector<TickRecorder*> recorders_;
  Rejections rejections_;
  InputBatch batch_;
  TickStats stats_;
  Mailbox<StatusSnapshot> status_;
  bool frozen_done_ = false;
  bool frozen_ = false;
  int freeze_request_ = -1;  // -1 none, 0 resume, 1 freeze
  bool stop_requested_ = false;
  uint64_t tick_ = 0;
  int64_t sim_time_ns_ = 0;
  int64_t slot_deadline_ns_ = 0;  // run(): the wall deadline of the running tick's slot (TickContext)
  int64_t run_cpu_ns_ = 0;
  uint64_t inputs_ = 0;
  uint64_t state_hash_ = StateHasher::kOffset;
  alloc::Counts allocs_after_freeze_{};
  std::atomic<bool> stopped_{false};
};

}  // namespace keel::kernel
