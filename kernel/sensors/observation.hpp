// Observations and trackers: what the sensors report of a contact, and the per-contact
// history the target motion analysis works from.
//
// An observation is {t, bearing, bearing_sigma, range, range_sigma, source, contact}:
// true bearing from the own ship (radians clockwise from north), its standard deviation,
// optionally a range (range_sigma_m > 0 when it has one), where it came from and which
// tracker (the crew's contact number, 1..kMaxTrackers) it belongs to. `contact` is the
// contact's identity in the exercise (scoring, plots); nothing in the solution uses it.
// The own ship's position at t travels with the observation: bearing-only analysis needs
// the observer's track.
//
// TrackerTable: fixed capacity (kMaxTrackers trackers x kHistory observations, a ring
// each: the oldest are overwritten). Association is by contact identity (the sensors know
// which contact they look at); a tracker is numbered in the order contacts were first
// observed. State hash: a running digest over every observation appended, plus counts.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "kernel/state_hash.hpp"

namespace keel::kernel::sensors {

enum class Source : uint8_t { kNone = 0, kPeriscope = 1, kSonar = 2 };

struct Observation {
  int64_t t_ns = 0;
  double bearing_rad = 0;        // true, [0, 2 pi)
  double bearing_sigma_rad = 0;
  double range_m = 0;            // valid when range_sigma_m > 0
  double range_sigma_m = 0;
  Source source = Source::kNone;
  uint8_t tracker = 0;           // 1..kMaxTrackers, 0 = none
  uint64_t contact = 0;          // the contact's exercise identity
  double own_north_m = 0, own_east_m = 0;  // observer at t
  [[nodiscard]] bool has_range() const noexcept { return range_sigma_m > 0; }
  void hash(StateHasher& h) const noexcept {
    h.i64(t_ns);
    h.f64(bearing_rad);
    h.f64(bearing_sigma_rad);
    h.f64(range_m);
    h.f64(range_sigma_m);
    h.value(source);
    h.value(tracker);
    h.u64(contact);
    h.f64(own_north_m);
    h.f64(own_east_m);
  }
};

inline constexpr size_t kMaxTrackers = 16;
inline constexpr size_t kHistory = 1024;  // observations kept per tracker (a ring)

struct Tracker {
  uint8_t number = 0;  // 0: free slot
  uint64_t contact = 0;
  uint8_t sources = 0;        // bit (1 << Source) for every source that contributed
  uint64_t observations = 0;  // appended since the tracker was opened (may exceed kHistory)
  int64_t first_t_ns = 0, last_t_ns = 0;
  Observation last{};
  bool held = false;          // the sonar still holds the contact (detected this interval)
  double signal_excess_db = 0;  // the sonar's last figure
  std::array<Observation, kHistory> ring{};
  // i-th oldest kept observation, i in [0, kept()).
  [[nodiscard]] size_t kept() const noexcept {
    return observations < kHistory ? static_cast<size_t>(observations) : kHistory;
  }
  [[nodiscard]] const Observation& oldest(size_t i) const noexcept {
    const size_t start = observations < kHistory ? 0 : static_cast<size_t>(observations % kHistory);
    return ring[(start + i) % kHistory];
  }
};

class TrackerTable {
 public:
  // The tracker of `contact`, opening one when new; nullptr when every slot is taken.
  Tracker* for_contact(uint64_t contact, int64_t t_ns) noexcept {
    for (auto& t : trackers_) {
      if (t.number != 0 && t.contact == contact) return &t;
    }
    for (size_t i = 0; i < trackers_.size(); ++i) {
      Tracker& t = trackers_[i];
      if (t.number == 0) {
        t.number = static_cast<uint8_t>(i + 1);
        t.contact = contact;
        t.first_t_ns = t_ns;
        ++opened_;
        h_.u64(contact);
        h_.i64(t_ns);
        return &t;
      }
    }
    ++full_;
    return nullptr;
  }
  [[nodiscard]] const Tracker* find_contact(uint64_t contact) const noexcept {
    for (const auto& t : trackers_) {
      if (t.number != 0 && t.contact == contact) return &t;
    }
    return nullptr;
  }
  void append(Tracker& t, Observation o) noexcept {
    o.tracker = t.number;
    t.ring[static_cast<size_t>(t.observations % kHistory)] = o;
    ++t.observations;
    t.last = o;
    t.last_t_ns = o.t_ns;
    t.sources = static_cast<uint8_t>(t.sources | (1u << static_cast<unsigned>(o.source)));
    o.hash(h_);
    ++appended_;
  }
  // Tracker by number (1..kMaxTrackers); nullptr when not open.
  [[nodiscard]] const Tracker* number(size_t n) const noexcept {
    if (n == 0 || n > kMaxTrackers || trackers_[n - 1].number == 0) return nullptr;
    return &trackers_[n - 1];
  }
  [[nodiscard]] Tracker* number(size_t n) noexcept {
    if (n == 0 || n > kMaxTrackers || trackers_[n - 1].number == 0) return nullptr;
    return &trackers_[n - 1];
  }
  [[nodiscard]] uint64_t opened() const noexcept { return opened_; }
  [[nodiscard]] uint64_t appended() const noexcept { return appended_; }
  [[nodiscard]] uint64_t full() const noexcept { return full_; }
  void hash_state(StateHasher& h) const noexcept {
    h.u64(h_.digest());
    h.u64(opened_);
    h.u64(appended_);
    h.u64(full_);
    for (const auto& t : trackers_) {
      h.boolean(t.held);
      h.f64(t.signal_excess_db);
    }
  }

 private:
  std::array<Tracker, kMaxTrackers> trackers_{};
  StateHasher h_;
  uint64_t opened_ = 0, appended_ = 0, full_ = 0;
};

}  // namespace keel::kernel::sensors
