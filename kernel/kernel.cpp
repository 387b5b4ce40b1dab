#include "kernel/kernel.hpp"

#include <cmath>
#include <stdexcept>

namespace keel::kernel {

std::optional<std::string> validate(const KernelConfig& cfg) {
  if (!std::isfinite(cfg.rate_hz) || cfg.rate_hz < 10.0 || cfg.rate_hz > 1000.0) {
    return "rate " + std::to_string(cfg.rate_hz) + " Hz is out of range, allowed 10 .. 1000 Hz";
  }
  const double dt_ns = 1e9 / cfg.rate_hz;
  if (std::abs(dt_ns - std::round(dt_ns)) > 1e-6) {
    return "rate " + std::to_string(cfg.rate_hz) +
           " Hz does not give a whole number of nanoseconds per tick";
  }
  if (cfg.max_catchup_ticks > 100) return "max_catchup_ticks must be at most 100";
  return std::nullopt;
}

Kernel::Kernel(const KernelConfig& cfg, Clock& clock)
    : cfg_(cfg), clock_(clock), dt_ns_(static_cast<int64_t>(std::llround(1e9 / cfg.rate_hz))) {
  if (auto err = validate(cfg)) throw std::invalid_argument(*err);
}

void Kernel::add_source(InputSource* source) {
  if (frozen_done_) throw std::logic_error("add_source after freeze");
  sources_.push_back(source);
}

void Kernel::add_component(Component* component) {
  if (frozen_done_) throw std::logic_error("add_component after freeze");
  components_.push_back(component);
}

void Kernel::add_recorder(TickRecorder* recorder) {
  if (frozen_done_) throw std::logic_error("add_recorder after freeze");
  recorders_.push_back(recorder);
}

void Kernel::freeze() {
  for (Component* c : components_) c->freeze();
  sources_.shrink_to_fit();
  components_.shrink_to_fit();
  recorders_.shrink_to_fit();
  frozen_done_ = true;
}

bool Kernel::finished() const noexcept {
  if (stop_requested_) return true;
  if (cfg_.max_ticks != 0 && stats_.ticks >= cfg_.max_ticks) return true;
  if (cfg_.max_sim_time_ns > 0 && sim_time_ns_ >= cfg_.max_sim_time_ns) return true;
  if (cfg_.stop_when_sources_exhausted) {
    for (const InputSource* s : sources_) {
      if (!s->exhausted()) return false;
    }
    return true;
  }
  return false;
}

void Kernel::tick_once() noexcept {
  if (freeze_request_ >= 0) {
    frozen_ = freeze_request_ == 1;
    freeze_request_ = -1;
  }
  TickContext ctx;
  ctx.tick = tick_;
  ctx.sim_time_ns = sim_time_ns_;
  ctx.dt_ns = dt_ns_;
  ctx.dt_s = static_cast<double>(dt_ns_) * 1e-9;
  ctx.frozen = frozen_;
  ctx.deadline_ns = slot_deadline_ns_;
  ctx.control = this;

  // Wall time on the kernel's clock every tick (vDSO); CPU time on sampled ticks only,
  // read inside the wall window so its own cost never makes CPU exceed wall.
  const bool sample_cpu = tick_ % TickStats::kCpuSampleEvery == 0;
  int64_t t = clock_.now_ns();
  const int64_t tick_start = t;
  const int64_t cpu_start = sample_cpu ? thread_cpu_time_ns() : 0;
  int64_t cpu_t = cpu_start;
  auto lap = [&](Phase p) {
    int64_t now = clock_.now_ns();
    stats_.record_phase(p, now - t);
    if (sample_cpu) {
      const int64_t cn = thread_cpu_time_ns();
      stats_.record_phase_cpu(p, cn - cpu_t);
      cpu_t = cn;
      now = clock_.now_ns();  // the CPU clock read counts in no phase's wall time
    }
    t = now;
  };

  batch_.clear(tick_);
  for (InputSource* s : sources_) s->poll(tick_, sim_time_ns_, batch_);
  inputs_ += batch_.size();
  if (batch_.size() > stats_.max_inputs_per_tick) stats_.max_inputs_per_tick = batch_.size();
  for (TickRecorder* r : recorders_) r->on_inputs(batch_);
  lap(Phase::kDrain);

  for (size_t i = 0; i < batch_.size(); ++i) {
    const InputView in = batch_[i];
    for (Component* c : components_) c->on_input(in, ctx);
  }
  for (Component* c : components_) c->arbitrate(ctx);
  lap(Phase::kArbitrate);

  if (!frozen_) {
    for (Component* c : components_) c->actuate(ctx);
  }
  lap(Phase::kActuate);

  if (!frozen_) {
    for (Component* c : components_) c->step(ctx);
    sim_time_ns_ += dt_ns_;
  }
  lap(Phase::kStep);

  for (Component* c : components_) c->emit(ctx);
  lap(Phase::kEmit);

  StateHasher h(state_hash_);
  h.u64(tick_);
  h.i64(sim_time_ns_);
  h.boolean(frozen_);
  h.u64(inputs_);
  rejections_.hash_state(h);
  for (const Component* c : components_) c->hash_state(h);
  state_hash_ = h.digest();
  for (TickRecorder* r : recorders_) r->on_tick_end(tick_, sim_time_ns_, state_hash_);

  ++tick_;
  ++stats_.ticks;
  const int64_t cpu_end = sample_cpu ? thread_cpu_time_ns() : 0;
  const int64_t tick_ns = clock_.now_ns() - tick_start;
  if (tick_ns > stats_.max_tick_ns) stats_.max_tick_ns = tick_ns;
  if (sample_cpu) {
    int64_t tick_cpu_ns = cpu_end - cpu_start;
    // Both clocks count the same nanoseconds; a real clock's wall window contains the CPU
    // window, so CPU > wall can only be the two clocks' granularity.
    if (!clock_.simulated() && tick_cpu_ns > tick_ns) tick_cpu_ns = tick_ns;
    ++stats_.cpu_samples;
    stats_.cpu_sampled_total_ns += tick_cpu_ns;
    if (tick_cpu_ns > stats_.max_tick_cpu_ns) stats_.max_tick_cpu_ns = tick_cpu_ns;
  }

  StatusSnapshot snap;
  snap.tick = tick_;
  snap.sim_time_ns = sim_time_ns_;
  snap.overruns = stats_.overruns;
  snap.skipped_slots = stats_.skipped_slots;
  snap.max_lateness_ns = stats_.max_lateness_ns;
  snap.inputs = inputs_;
  snap.rejected = rejections_.total();
  snap.frozen = frozen_;
  for (const Component* c : components_) c->status(snap.figures);
  status_.write(snap);
}

void Kernel::run_one_tick() noexcept {
  const alloc::Counts base = alloc::this_thread();
  tick_once();
  const alloc::Counts d = alloc::delta(base);
  allocs_after_freeze_.allocs += d.allocs;
  allocs_after_freeze_.frees += d.frees;
}

void Kernel::run(const std::atomic<bool>& stop) noexcept {
  const alloc::Counts base = alloc::this_thread();
  const int64_t cpu0 = thread_cpu_time_ns();
  const int64_t t0 = clock_.now_ns();
  uint64_t slot = 0;
  uint32_t late_streak = 0;
  while (!stop.load(std::memory_order_relaxed) && !finished()) {
    const int64_t deadline = t0 + static_cast<int64_t>(slot) * dt_ns_;
    int64_t now = clock_.now_ns();
    while (now < deadline) {
      clock_.sleep_until_ns(deadline);  // EINTR: re-check the stop flag
      if (stop.load(std::memory_order_relaxed)) break;
      now = clock_.now_ns();
    }
    if (now < deadline) break;  // stopped while sleeping
    stats_.record_lateness(now - deadline);
    slot_deadline_ns_ = clock_.simulated() ? 0 : deadline;
    tick_once();

    const int64_t end = clock_.now_ns();
    ++slot;
    const int64_t next_deadline = t0 + static_cast<int64_t>(slot) * dt_ns_;
    if (end > next_deadline) {
      ++stats_.overruns;
      if (++late_streak > cfg_.max_catchup_ticks) {
        const uint64_t resume = static_cast<uint64_t>((end - t0) / dt_ns_) + 1;
        stats_.skipped_slots += resume - slot;
        slot = resume;
        late_streak = 0;
      }
    } else {
      late_streak = 0;
    }
  }
  slot_deadline_ns_ = 0;  // run_one_tick() after run(): no deadline
  const alloc::Counts d = alloc::delta(base);
  allocs_after_freeze_.allocs += d.allocs;  // accumulates over run() and run_one_tick()
  allocs_after_freeze_.frees += d.frees;
  run_cpu_ns_ += thread_cpu_time_ns() - cpu0;
  stopped_.store(true, std::memory_order_release);
}

}  // namespace keel::kernel
