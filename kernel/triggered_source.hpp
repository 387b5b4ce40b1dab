// A scenario's triggered orders (`when`, config/scenario.hpp) as an InputSource: a chain
// of entries, each armed when the one before it fired (the first at a given time), each
// pushed in the drain phase of the first tick whose own-ship state (published at the end
// of the previous tick) has reached its value, crossing it from the side it was on when
// armed. The pushed bytes are ordinary kOrder inputs: logged and arbitrated like any other,
// so a replay takes them from the input log and never evaluates a condition.
// Built at configure (allocates then); poll() never allocates, blocks or throws.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "kernel/input.hpp"
#include "kernel/ownship.hpp"

namespace keel::kernel {

enum class Trigger : uint8_t {
  kHeadingChangeDeg = 1,
  kPitchDeg,
  kDepthM,
  kDepthChangeM,
  kSpeedMps,
  kYawRateDps,
  kAfterS,
};

class TriggeredSource final : public InputSource {
 public:
  struct Entry {
    Trigger when = Trigger::kAfterS;
    double value = 0;
    bool after_timed = false;  // armed at armed_at_ns (the entry before it was timed)
    int64_t armed_at_ns = 0;
    std::vector<uint8_t> bytes;
  };
  TriggeredSource(std::vector<Entry> entries, const OwnShip& own, uint8_t channel = 0)
      : entries_(std::move(entries)), own_(own), channel_(channel) {}

  void poll(uint64_t /*tick*/, int64_t sim_time_ns, InputBatch& batch) noexcept override {
    track();
    while (next_ < entries_.size()) {
      const Entry& e = entries_[next_];
      if (!armed_) {
        if (e.after_timed && sim_time_ns < e.armed_at_ns) return;
        armed_ = true;
        armed_ns_ = e.after_timed ? e.armed_at_ns : fired_ns_;
        side_ = quantity(e.when, sim_time_ns) >= e.value;
      }
      const double x = quantity(e.when, sim_time_ns);
      const bool reached = e.when == Trigger::kAfterS ? x >= e.value : (x >= e.value) != side_ || x == e.value;
      if (!reached) return;
      if (batch.push(InputKind::kOrder, channel_, sim_time_ns, e.bytes) != Status::kOk) return;
      ++next_;
      armed_ = false;
      fired_ns_ = sim_time_ns;
    }
  }
  [[nodiscard]] bool exhausted() const noexcept override { return next_ >= entries_.size(); }
  [[nodiscard]] size_t fired() const noexcept { return next_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr double kDeg = kPi / 180.0;
  // Unwrapped heading and the start values, from each tick's own-ship sample.
  void track() noexcept {
    if (!started_) {
      started_ = true;
      start_heading_rad_ = own_.heading_rad;
      last_heading_rad_ = own_.heading_rad;
      start_depth_m_ = own_.pos_ned_m[2];
      return;
    }
    double d = own_.heading_rad - last_heading_rad_;
    if (d > kPi) d -= 2 * kPi;
    if (d < -kPi) d += 2 * kPi;
    change_rad_ += d;
    last_heading_rad_ = own_.heading_rad;
  }
  [[nodiscard]] double quantity(Trigger t, int64_t sim_time_ns) const noexcept {
    switch (t) {
      case Trigger::kHeadingChangeDeg: return change_rad_ / kDeg;
      case Trigger::kPitchDeg: return own_.pitch_rad / kDeg;
      case Trigger::kDepthM: return own_.pos_ned_m[2];
      case Trigger::kDepthChangeM: return own_.pos_ned_m[2] - start_depth_m_;
      case Trigger::kSpeedMps: return own_.speed_mps;
      case Trigger::kYawRateDps: return own_.rate_body_rps[2] / kDeg;
      case Trigger::kAfterS: return static_cast<double>(sim_time_ns - armed_ns_) * 1e-9;
    }
    return 0.0;
  }

  std::vector<Entry> entries_;
  const OwnShip& own_;
  uint8_t channel_;
  size_t next_ = 0;
  bool armed_ = false;
  bool side_ = false;  // the quantity was >= the value when armed
  int64_t armed_ns_ = 0, fired_ns_ = 0;
  bool started_ = false;
  double start_heading_rad_ = 0, last_heading_rad_ = 0, change_rad_ = 0, start_depth_m_ = 0;
};

}  // namespace keel::kernel
