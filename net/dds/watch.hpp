// Watching a running Keel over DDS (keel-render and other displays): the newest own-ship
// samples, the remote entities and the master state, taken on a thread of this library,
// copied out under a lock. Cyclone-free header.
//
// A watcher never slows the kernel: vehicle_state is best effort, keep last 1, so a
// watcher that falls behind simply misses samples (counted here as gaps in the tick
// sequence); remote_entities and master_state are reliable but Keel's writers never wait
// for a reader (its dds-pub thread does the writing, never the kernel thread).
// Several watchers may run at once, each in its own process.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kernel/control_fields.hpp"

namespace keel::net::dds {

struct WatchVehicle {
  int64_t t_sample_ns = 0;
  uint64_t tick = 0;
  std::array<double, 3> pos_ned_m{};
  double roll_rad = 0, pitch_rad = 0, heading_rad = 0;
  std::array<double, 3> vel_ned_mps{};
  double speed_mps = 0;
  bool surfaced = false;
};

struct WatchEntity {
  uint16_t site = 0, application = 0, entity = 0;
  int64_t t_sample_ns = 0;
  uint8_t kind = 0, domain = 0, category = 0, force_id = 0;
  std::array<double, 3> pos_ned_m{};
  double heading_rad = 0, pitch_rad = 0, roll_rad = 0;
  std::array<char, 12> marking{};  // NUL-terminated, printable ASCII only
};

struct WatchMaster {
  bool valid = false;
  int64_t t_sample_ns = 0;
  std::array<double, kernel::kFieldCount> controls{};  // kernel::Field order (MasterState_ controls[])
  // Own weapons in flight (MasterState_ weapons.flights, the first flights_shown).
  struct Flight {
    uint16_t site = 0, application = 0, entity = 0;
    uint8_t kind = 0;  // 1 torpedo, 2 harpoon, 3 tomahawk
    double north_m = 0, east_m = 0, up_m = 0, heading_deg = 0, speed_kn = 0;
  };
  size_t flights_shown = 0;
  std::array<Flight, 16> flights{};
};

// An own weapon's track as this watcher saw it in the master state (one point per 2 m run).
struct WatchFlightTrack {
  uint16_t site = 0, application = 0, entity = 0;
  uint8_t kind = 0;          // 1 torpedo, 2 harpoon, 3 tomahawk
  bool in_flight = false;    // in the newest master state (false: detonated or gone)
  WatchMaster::Flight last;  // where it was last seen
  std::vector<std::array<double, 3>> points;  // north, east, up (oldest first, at most kFlightPoints)
};

struct WatchCounts {
  uint64_t vehicle = 0, vehicle_gaps = 0, master = 0, entity = 0, disposed = 0;
};

class Watcher {
 public:
  static constexpr size_t kHistory = 64;  // own-ship samples kept for interpolation
  // Joins `domain_id` (CYCLONEDDS_URI or the compiled-in loopback configuration) and
  // starts the taking thread. nullptr and `error` on failure.
  static std::unique_ptr<Watcher> create(uint32_t domain_id, std::string& error);
  ~Watcher();
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

  // The newest own-ship samples, oldest first (at most kHistory).
  [[nodiscard]] std::vector<WatchVehicle> vehicle_history() const;
  [[nodiscard]] std::vector<WatchEntity> entities() const;
  [[nodiscard]] WatchMaster master() const;
  static constexpr size_t kFlightPoints = 4000;
  // Every own weapon seen in flight since the watcher started, with its track.
  [[nodiscard]] std::vector<WatchFlightTrack> flight_tracks() const;
  [[nodiscard]] WatchCounts counts() const;

  struct Impl;

 private:
  explicit Watcher(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace keel::net::dds
