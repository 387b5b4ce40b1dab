// A kernel component: one part of the tick (F Prime's rate-group member). The topology
// (app/topology.cpp) constructs components during configure, in the order they run;
// the kernel calls each phase on every component in that order, every tick:
//   drain (sources only) -> arbitrate (on_input for each input, then arbitrate)
//   -> actuate -> step -> emit, then hash_state for the chained state hash.
// Run-phase methods are noexcept and must not allocate, block or format text.
#pragma once

#include <cstdint>
#include <string_view>

#include "kernel/input.hpp"
#include "kernel/state_hash.hpp"

namespace keel::kernel {

class KernelControl;

struct TickContext {
  uint64_t tick = 0;         // index of this tick, from 0
  int64_t sim_time_ns = 0;   // simulated time at the start of this tick
  int64_t dt_ns = 0;         // fixed step
  double dt_s = 0.0;
  bool frozen = false;       // DIS Stop/Freeze: actuate and step are skipped
  // The wall (the kernel clock's, CLOCK_MONOTONIC) deadline of this tick's slot, t0 + slot·dt;
  // 0 when the clock is simulated or the tick has no deadline (run_one_tick). Not simulation
  // state: a component may use it only to schedule its own I/O threads (the DDS publisher
  // sleeps to the next one), never in what it computes or hashes.
  int64_t deadline_ns = 0;
  KernelControl* control = nullptr;
};

// What components may ask of the kernel during a tick (applied at the tick boundary).
class KernelControl {
 public:
  virtual ~KernelControl() = default;
  virtual void request_freeze(bool frozen) noexcept = 0;
  virtual void request_stop() noexcept = 0;
};

// Up to kMaxFigures named numbers for the once-a-second status line (names are literals).
struct StatusFigures {
  static constexpr int kMaxFigures = 8;
  struct Figure {
    const char* name;
    double value;
    const char* format;  // printf format for the value, e.g. "%.1f"
  };
  Figure figures[kMaxFigures]{};
  int count = 0;
  void add(const char* name, double value, const char* format = "%.1f") noexcept {
    if (count < kMaxFigures) figures[count++] = {name, value, format};
  }
};

class Component {
 public:
  virtual ~Component() = default;
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;

  // Configure -> freeze: the last call allowed to allocate (reserve, open, spawn threads).
  virtual void freeze() {}

  virtual void on_input(const InputView& /*input*/, const TickContext& /*ctx*/) noexcept {}
  virtual void arbitrate(const TickContext& /*ctx*/) noexcept {}
  virtual void actuate(const TickContext& /*ctx*/) noexcept {}
  virtual void step(const TickContext& /*ctx*/) noexcept {}
  virtual void emit(const TickContext& /*ctx*/) noexcept {}

  // Feed every field of the simulation state this component owns (not I/O statistics).
  virtual void hash_state(StateHasher& /*h*/) const noexcept {}
  // Figures for the status line (called on the kernel thread; values only, no text).
  virtual void status(StatusFigures& /*out*/) const noexcept {}
};

}  // namespace keel::kernel
