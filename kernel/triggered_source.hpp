// A scenario's triggered orders (`when`, config/scenario.hpp) as an InputSource: a chain
// of entries, each armed when the one before it fired (the first at a given time), each
// pushed in the drain phase of the first tick whose own-ship state (published at the end
// of the previous tick) has reached its value, crossing it from the side it was on when
// armed. The pushed bytes are ordinary kOrder inputs: logged and arbitrated like any other,
// so a replay takes them from the input log and never evaluates a condition.
//
// Events (periscope_mark, torpedo_fire, solution_send, ...: FieldKind::kEvent) act on a
// rising edge, as a console's button does. An entry that sets one carries `release` (the
// same fields back to 0), pushed in the first tick after the entry fired, as the topology
// releases a timed order's events one tick later; until the release is in, no other entry
// with a release fires (its press would be no edge), so each event order acts once and the
// next acts again: at the earliest two ticks later. Entries without events are not held.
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
    std::vector<uint8_t> release;  // the entry's event fields back to 0 (empty: no event)
  };
  TriggeredSource(std::vector<Entry> entries, const OwnShip& own, uint8_t channel = 0)
      : entries_(std::move(entries)), own_(own), channel_(channel) {}

  void poll(uint64_t /*tick*/, int64_t sim_time_ns, InputBatch& batch) noexcept override {
    track();
    bool released_now = false;
    if (pending_release_ != nullptr && sim_time_ns > fired_ns_) {  // the tick after the press
      if (batch.push(InputKind::kOrder, channel_, sim_time_ns, *pending_release_) != Status::kOk) return;
      pending_release_ = nullptr;
      released_now = true;
      ++releases_;
    }
    while (next_ < entries_.size()) {
      const Entry& e = entries_[next_];
      // A press waits for the release before it (in, and a tick old).
      if (!e.release.empty() && (pending_release_ != nullptr || released_now)) return;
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
      if (!e.release.empty()) pending_release_ = &e.release;
    }
  }
  [[nodiscard]] bool exhausted() const noexcept override {
    return next_ >= entries_.size() && pending_release_ == nullptr;
  }
  [[nodiscard]] size_t fired() const noexcept { return next_; }
  [[nodiscard]] size_t releases() const noexcept { return releases_; }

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
  const std::vector<uint8_t>* pending_release_ = nullptr;  // into entries_ (never resized after build)
  size_t releases_ = 0;
  bool started_ = false;
  double start_heading_rad_ = 0, last_heading_rad_ = 0, change_rad_ = 0, start_depth_m_ = 0;
};

}  // namespace keel::kernel
