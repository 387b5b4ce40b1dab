// Per-tick deadline statistics: overruns, skipped slots, lateness (max and a 1-2-5
// histogram), execution time per phase. Updated by the kernel thread only; read by the
// status line and the summary (copies, so no locking is needed for a snapshot).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace keel::kernel {

enum class Phase : uint8_t { kDrain = 0, kArbitrate = 1, kActuate = 2, kStep = 3, kEmit = 4 };
inline constexpr size_t kPhaseCount = 5;
inline constexpr std::array<std::string_view, kPhaseCount> kPhaseNames{
    "drain", "arbitrate", "actuate", "step", "emit"};

struct PhaseTime {
  int64_t max_ns = 0;
  int64_t total_ns = 0;
};

// Lateness histogram bucket upper bounds in microseconds (1-2-5 series); the last bucket
// is open-ended.
inline constexpr std::array<int64_t, 15> kLatenessBucketsUs{
    10, 20, 50, 100, 200, 500, 1'000, 2'000, 5'000, 10'000, 20'000, 50'000, 100'000, 200'000,
    500'000};

// Lateness percentiles (the summary's lateness_us, beside cyclictest's histogram): a
// log-linear histogram in microseconds, exact below 32 us, then 16 bins per octave (6 %
// wide) up to 2^30 us. Fixed size: recording is a few instructions and no allocation.
inline constexpr size_t kLatenessFineExact = 32;
inline constexpr size_t kLatenessFineBins = kLatenessFineExact + 25 * 16 + 1;
[[nodiscard]] constexpr size_t lateness_fine_bin(int64_t us) noexcept {
  if (us < 0) return 0;
  const auto u = static_cast<uint64_t>(us);
  if (u < kLatenessFineExact) return static_cast<size_t>(u);
  const int e = 63 - __builtin_clzll(u);  // >= 5
  if (e >= 30) return kLatenessFineBins - 1;
  return kLatenessFineExact + static_cast<size_t>(e - 5) * 16 + static_cast<size_t>((u >> (e - 4)) & 15U);
}
// The lowest lateness (us) a bin holds.
[[nodiscard]] constexpr int64_t lateness_fine_floor_us(size_t b) noexcept {
  if (b < kLatenessFineExact) return static_cast<int64_t>(b);
  if (b >= kLatenessFineBins - 1) return int64_t{1} << 30;
  const size_t e = (b - kLatenessFineExact) / 16 + 5, sub = (b - kLatenessFineExact) % 16;
  return static_cast<int64_t>((uint64_t{16} + sub) << (e - 4));
}

struct TickStats {
  uint64_t ticks = 0;          // ticks executed
  uint64_t overruns = 0;       // ticks that ended after the next tick's deadline
  uint64_t skipped_slots = 0;  // grid slots dropped by the catch-up limit
  int64_t max_lateness_ns = 0; // worst (tick start - its deadline)
  int64_t last_lateness_ns = 0;
  int64_t lateness_total_ns = 0;  // sum over the ticks (mean = total / ticks)
  int64_t max_tick_ns = 0;     // worst execution time of a whole tick (the kernel's clock)
  // CPU time (thread CPU clock: the work done, without preemption; steal still counts) is
  // read on one tick in kCpuSampleEvery only: the clock has no vDSO path (a system call
  // of about 1.4 us on a VM), so reading it twice a tick cost more than an RK4 step; a
  // sampled tick reads it 7 times (the phases), ~10 us, so one in 32 was still 7% of a
  // batch tick, one in 64 is 3%. The sampled tick's CPU window lies inside its wall window,
  // so on a real clock max_tick_cpu_ns <= max_tick_ns.
  static constexpr uint64_t kCpuSampleEvery = 64;
  int64_t max_tick_cpu_ns = 0; // worst CPU time of the sampled ticks
  uint64_t cpu_samples = 0;    // ticks whose CPU time was read
  int64_t cpu_sampled_total_ns = 0;
  std::array<PhaseTime, kPhaseCount> phase_cpu{};  // CPU per phase, sampled ticks only
  size_t max_inputs_per_tick = 0;  // largest batch drained in one tick: the intake bound
  std::array<uint64_t, kLatenessBucketsUs.size() + 1> lateness_hist{};
  std::array<PhaseTime, kPhaseCount> phase{};
  std::array<uint32_t, kLatenessFineBins> lateness_fine{};

  // The q-quantile (0..1) of the ticks' lateness in microseconds: the floor of the bin
  // holding it (exact below 32 us, within 6 % above); 0 before the first tick.
  [[nodiscard]] int64_t lateness_quantile_us(double q) const noexcept {
    uint64_t n = 0;
    for (const uint32_t c : lateness_fine) n += c;
    if (n == 0) return 0;
    const double want = q * static_cast<double>(n);
    uint64_t acc = 0;
    for (size_t b = 0; b < lateness_fine.size(); ++b) {
      acc += lateness_fine[b];
      if (acc > 0 && static_cast<double>(acc) >= want) return lateness_fine_floor_us(b);
    }
    return lateness_fine_floor_us(lateness_fine.size() - 1);
  }

  void record_lateness(int64_t lateness_ns) noexcept {
    last_lateness_ns = lateness_ns;
    lateness_total_ns += lateness_ns;
    if (lateness_ns > max_lateness_ns) max_lateness_ns = lateness_ns;
    const int64_t us = lateness_ns / 1000;
    size_t b = 0;
    while (b < kLatenessBucketsUs.size() && us >= kLatenessBucketsUs[b]) ++b;
    ++lateness_hist[b];
    ++lateness_fine[lateness_fine_bin(us)];
  }
  void record_phase(Phase p, int64_t ns) noexcept {
    auto& pt = phase[static_cast<size_t>(p)];
    pt.total_ns += ns;
    if (ns > pt.max_ns) pt.max_ns = ns;
  }
  void record_phase_cpu(Phase p, int64_t ns) noexcept {
    auto& pt = phase_cpu[static_cast<size_t>(p)];
    pt.total_ns += ns;
    if (ns > pt.max_ns) pt.max_ns = ns;
  }
};

}  // namespace keel::kernel
