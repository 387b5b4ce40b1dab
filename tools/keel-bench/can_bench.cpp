// CAN consoles on the kernel thread.
//  - BM_CanSaturatedBusTick: one 50 Hz tick carrying a saturated 1 Mbit/s bus (160 classic
//    frames: ~8,000 frames/s, the most a 1 Mbit/s bus carries with 8-byte frames),
//    authenticated HelmSurfaces/heartbeats from a station holding the helm, through the
//    real kernel: drain (InputBatch), CanConsoles (decode, AES-CMAC verify, stage), crew
//    arbiter, CanMasterOut (master-state frames). Counters: frames_per_s (ingested and
//    decoded with authentication), tick_budget_used (tick time / 20 ms: the deadline is
//    missed above 1), lost (frames not decoded: must be 0), refused (must be 0).
//  - BM_CanDecodeAuthPerFrame: the same, per frame.
//  - BM_CanEncodeMasterState: encoding every master-state frame (8 frames + 1 station).
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <vector>

#include "kernel/clock.hpp"
#include "kernel/crew/arbiter.hpp"
#include "kernel/kernel.hpp"
#include "panels_can/console_frames.hpp"
#include "panels_can/consoles.hpp"
#include "panels_can/keel_consoles.hpp"

namespace {

using namespace keel;
using namespace keel::panels_can;
namespace crew = keel::kernel::crew;

constexpr size_t kFramesPerTick = 160;  // 8,000 frames/s at 50 Hz
constexpr size_t kTicks = 1500;

class TickFrames final : public kernel::InputSource {
 public:
  std::vector<std::vector<hal::CanFrame>> ticks;
  size_t next = 0;
  void poll(uint64_t, int64_t, kernel::InputBatch& batch) noexcept override {
    if (next >= ticks.size()) return;
    std::array<uint8_t, hal::kCanWireMax> w{};
    for (const auto& f : ticks[next]) {
      const size_t n = hal::to_wire(f, w);
      (void)batch.push(kernel::InputKind::kCanFrame, 0, 0, {w.data(), n});
    }
    ++next;
  }
};

class NullTx final : public hal::CanTx {
 public:
  uint64_t frames = 0;
  bool transmit(const hal::CanFrame&) noexcept override {
    ++frames;
    return true;
  }
  void flush() noexcept override {}
};

struct Bench {
  kernel::SimClock clock;
  std::unique_ptr<kernel::Kernel> kernel;
  kernel::ControlState ctl;
  kernel::OwnShip own;
  crew::CrewConfig cfg;
  std::unique_ptr<crew::Arbiter> arb;
  std::unique_ptr<CanConsoles> can;
  std::unique_ptr<CanMasterOut> out;
  TickFrames src;
  NullTx tx;
  crew::Signer signer;

  Bench() {
    crew::StationKey k;
    k.id = 1;
    k.name = "helm";
    for (size_t i = 0; i < k.key.size(); ++i) k.key[i] = static_cast<uint8_t>(i * 13 + 5);
    cfg.keys.push_back(k);
    cfg.keys_loaded = true;
    std::string err;
    (void)signer.configure(1, k.key, err);
    kernel::KernelConfig kc;
    kc.rate_hz = 50;
    kernel = std::make_unique<kernel::Kernel>(kc, clock);
    arb = std::make_unique<crew::Arbiter>(cfg, ctl, own, kernel->rejections());
    (void)arb->configure(err);
    can = std::make_unique<CanConsoles>(ConsolesConfig{}, *arb, kernel->rejections());
    out = std::make_unique<CanMasterOut>(ConsolesConfig{}, *arb, *can, own, &tx);
    // Tick 0: heartbeat + claim; then kTicks saturated ticks.
    auto frame = [&](size_t mi, std::initializer_list<std::pair<const char*, double>> v) {
      ConsoleFrameBuilder b(dbc::kMessages[mi], 1);
      for (auto [n, x] : v) (void)b.set(n, x);
      (void)sign_classic(b, signer, signer.next_counter());
      return b.frame();
    };
    src.ticks.push_back({frame(dbc::kHeartbeat, {{"console_kind", 1}}),
                         frame(dbc::kRoleRequest, {{"role", 0}, {"request", 1}})});
    for (size_t t = 0; t < kTicks; ++t) {
      std::vector<hal::CanFrame> fs;
      for (size_t i = 0; i < kFramesPerTick; ++i) {
        if (i == 0 && t % 5 == 0) {
          fs.push_back(frame(dbc::kHeartbeat, {{"console_kind", 1}}));
        } else {
          fs.push_back(frame(dbc::kHelmSurfaces, {{"rudder_deg", static_cast<double>((t + i) % 60) - 30.0}}));
        }
      }
      src.ticks.push_back(std::move(fs));
    }
    kernel->add_source(&src);
    kernel->add_component(can.get());
    kernel->add_component(arb.get());
    kernel->add_component(out.get());
    kernel->freeze();
    kernel->run_one_tick();  // the claim
  }
};

void BM_CanSaturatedBusTick(benchmark::State& state) {
  Bench b;
  const uint64_t in0 = b.can->frames_in();
  double worst_us = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    b.kernel->run_one_tick();
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (us > worst_us) worst_us = us;
  }
  const uint64_t decoded = b.can->frames_in() - in0;
  const auto iters = static_cast<double>(state.iterations());
  state.counters["worst_tick_us"] = worst_us;
  state.counters["worst_tick_budget"] = worst_us / 20000.0;  // > 1: a 50 Hz deadline missed
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(decoded), benchmark::Counter::kIsRate);
  state.counters["frames_per_tick"] = static_cast<double>(decoded) / iters;
  state.counters["lost"] = iters * kFramesPerTick - static_cast<double>(decoded);
  state.counters["refused"] = static_cast<double>(b.kernel->rejections().total());
  state.counters["coalesced"] = static_cast<double>(b.can->frames_coalesced());
  state.counters["master_frames"] = static_cast<double>(b.tx.frames);
  state.counters["helm_held"] = b.arb->holder(crew::Role::kHelmsman) == 1 ? 1 : 0;
}
BENCHMARK(BM_CanSaturatedBusTick)->Iterations(kTicks)->Unit(benchmark::kMicrosecond);

void BM_CanDecodeAuthPerFrame(benchmark::State& state) {
  Bench b;
  const uint64_t in0 = b.can->frames_in();
  for (auto _ : state) b.kernel->run_one_tick();
  const uint64_t decoded = b.can->frames_in() - in0;
  state.SetItemsProcessed(static_cast<int64_t>(decoded));
  state.counters["ns_per_frame"] = benchmark::Counter(
      static_cast<double>(decoded), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CanDecodeAuthPerFrame)->Iterations(kTicks)->Unit(benchmark::kMicrosecond);

void BM_CanEncodeMasterState(benchmark::State& state) {
  Bench b;
  std::array<hal::CanFrame, 27 + crew::kMaxStations + 1> frames{};
  size_t n = 0;
  for (auto _ : state) {
    n = b.out->encode_master(b.arb->last_master(), frames);
    benchmark::DoNotOptimize(frames.data());
  }
  state.counters["frames"] = static_cast<double>(n);
}
BENCHMARK(BM_CanEncodeMasterState);

}  // namespace
