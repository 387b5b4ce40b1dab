// Shared parts of the libFuzzer targets that drive inputs through the kernel (tools/fuzz/,
// built by mk/fuzz.mk against the fuzz library in build/fuzz): a kernel on the simulated
// clock with the real crew arbiter and CAN consoles, three stations with fixed keys (so a
// target can sign what it sends and reach the code behind authentication), a source that
// hands queued inputs to the next tick, and a reader over the fuzzer's bytes.
// Fresh per fuzz input: nothing carries over from one input to the next.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kernel/clock.hpp"
#include "kernel/crew/arbiter.hpp"
#include "kernel/crew/auth.hpp"
#include "kernel/kernel.hpp"
#include "panels_can/consoles.hpp"

namespace keel::fuzz {

// Consumes the fuzzer's bytes front to back; reads past the end give zeros.
class Bytes {
 public:
  explicit Bytes(std::span<const uint8_t> b) noexcept : b_(b) {}
  [[nodiscard]] bool empty() const noexcept { return at_ >= b_.size(); }
  [[nodiscard]] size_t left() const noexcept { return empty() ? 0 : b_.size() - at_; }
  uint8_t u8() noexcept { return empty() ? 0 : b_[at_++]; }
  uint64_t u64() noexcept {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(u8()) << (8 * i);
    return v;
  }
  // Up to n bytes (fewer at the end).
  std::span<const uint8_t> take(size_t n) noexcept {
    const size_t k = n < left() ? n : left();
    const std::span<const uint8_t> s = b_.subspan(at_, k);
    at_ += k;
    return s;
  }

 private:
  std::span<const uint8_t> b_;
  size_t at_ = 0;
};

// Inputs queued by the target, all handed to the next tick.
class QueueSource final : public kernel::InputSource {
 public:
  struct Item {
    kernel::InputKind kind;
    std::vector<uint8_t> bytes;
  };
  QueueSource() { items_.reserve(256); }
  void add(kernel::InputKind kind, std::span<const uint8_t> bytes) {
    items_.push_back({kind, std::vector<uint8_t>(bytes.begin(), bytes.end())});
  }
  void poll(uint64_t, int64_t, kernel::InputBatch& batch) noexcept override {
    for (; next_ < items_.size(); ++next_) {
      if (batch.push(items_[next_].kind, 0, 0, items_[next_].bytes) != Status::kOk) break;
    }
  }

 private:
  std::vector<Item> items_;
  size_t next_ = 0;
};

inline constexpr int kStations = 3;  // stations 1..3 hold keys

inline kernel::crew::Key station_key(int id) {
  kernel::crew::Key k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(static_cast<size_t>(id) * 31 + i * 7);
  return k;
}

inline kernel::KernelConfig rig_kernel_config() {
  kernel::KernelConfig kc;
  kc.rate_hz = 50;
  return kc;
}

inline kernel::crew::CrewConfig rig_crew_config() {
  kernel::crew::CrewConfig cfg;
  for (int id = 1; id <= kStations; ++id) {
    kernel::crew::StationKey k;
    k.id = static_cast<uint8_t>(id);
    k.name = "console-" + std::to_string(id);
    k.key = station_key(id);
    cfg.keys.push_back(k);
  }
  cfg.keys_loaded = true;
  return cfg;
}

// Held in place (CrewRig::fresh) so each input reuses the memory of the last: the kernel's
// input batch and the components are megabytes, and faulting them in anew per input
// would cost more than the input itself.
struct CrewRig {
  kernel::SimClock clock;
  kernel::Kernel kernel{rig_kernel_config(), clock};
  kernel::ControlState ctl;
  kernel::OwnShip own;
  kernel::crew::CrewConfig cfg = rig_crew_config();
  kernel::crew::Arbiter arb{cfg, ctl, own, kernel.rejections()};
  panels_can::CanConsoles can{panels_can::ConsolesConfig{}, arb, kernel.rejections()};
  QueueSource src;
  std::array<kernel::crew::Signer, kStations + 1> signers;  // [1..kStations]

  CrewRig() {
    std::string err;
    for (const kernel::crew::StationKey& k : cfg.keys) {
      if (!signers[k.id].configure(k.id, k.key, err)) __builtin_trap();
    }
    if (!arb.configure(err)) __builtin_trap();
    kernel.add_source(&src);
    kernel.add_component(&can);
    kernel.add_component(&arb);
    kernel.freeze();
  }
  CrewRig(const CrewRig&) = delete;
  CrewRig& operator=(const CrewRig&) = delete;

  // A new rig for this input, in the storage of the last one.
  static CrewRig& fresh() {
    static std::optional<CrewRig> rig;
    rig.reset();
    return rig.emplace();
  }
  // One tick; traps when the run phase allocated (decoding never allocates).
  void tick() {
    kernel.run_one_tick();
    if (kernel.allocs_after_freeze().allocs != 0) __builtin_trap();
  }
};

}  // namespace keel::fuzz
