#include "net/dds/watch.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "net/dds/participant.hpp"

namespace keel::net::dds {

struct Watcher::Impl {
  std::unique_ptr<Participant> pp;
  dds_entity_t vehicle = 0, master = 0, remotes = 0, waitset = 0;
  std::thread thread;
  std::atomic<bool> stop{false};
  mutable std::mutex mu;
  std::deque<WatchVehicle> history;
  std::map<std::tuple<uint16_t, uint16_t, uint16_t>, WatchEntity> entities;
  WatchMaster last_master;
  std::map<std::tuple<uint16_t, uint16_t, uint16_t>, WatchFlightTrack> flights;
  WatchCounts counts;

  void note_flights() {  // under mu, after last_master changed
    for (auto& [k, t] : flights) t.in_flight = false;
    for (size_t j = 0; j < last_master.flights_shown; ++j) {
      const WatchMaster::Flight& f = last_master.flights[j];
      WatchFlightTrack& t = flights[std::make_tuple(f.site, f.application, f.entity)];
      t.site = f.site;
      t.application = f.application;
      t.entity = f.entity;
      t.kind = f.kind;
      t.in_flight = true;
      t.last = f;
      const bool moved = t.points.empty() || std::hypot(t.points.back()[0] - f.north_m, t.points.back()[1] - f.east_m,
                                                        t.points.back()[2] - f.up_m) > 2.0;
      if (moved && t.points.size() < Watcher::kFlightPoints) t.points.push_back({f.north_m, f.east_m, f.up_m});
    }
  }

  void take() {
    constexpr int32_t kBatch = 16;
    {
      std::array<VehicleStateMsg, kBatch> s{};
      std::array<void*, kBatch> p{};
      std::array<dds_sample_info_t, kBatch> info{};
      for (size_t i = 0; i < p.size(); ++i) p[i] = &s[i];
      const dds_return_t n = dds_take(vehicle, p.data(), info.data(), kBatch, kBatch);
      std::lock_guard<std::mutex> lock(mu);
      for (int32_t i = 0; i < n; ++i) {
        const auto k = static_cast<size_t>(i);
        if (!info[k].valid_data) continue;
        const VehicleStateMsg& m = s[k];
        WatchVehicle v;
        v.t_sample_ns = m.t_sample_ns;
        v.tick = m.tick;
        for (size_t j = 0; j < 3; ++j) {
          v.pos_ned_m[j] = m.pos_ned_m[j];
          v.vel_ned_mps[j] = m.vel_ned_mps[j];
        }
        v.roll_rad = m.roll_rad;
        v.pitch_rad = m.pitch_rad;
        v.heading_rad = m.heading_rad;
        v.speed_mps = m.speed_mps;
        v.surfaced = m.surfaced;
        if (!history.empty() && v.t_sample_ns <= history.back().t_sample_ns) continue;  // stale or repeated
        if (!history.empty() && v.tick > history.back().tick + 1) counts.vehicle_gaps += v.tick - history.back().tick - 1;
        history.push_back(v);
        while (history.size() > kHistory) history.pop_front();
        ++counts.vehicle;
      }
    }
    {
      std::array<MasterStateMsg, 2> s{};
      std::array<void*, 2> p{&s[0], &s[1]};
      std::array<dds_sample_info_t, 2> info{};
      const dds_return_t n = dds_take(master, p.data(), info.data(), 2, 2);
      std::lock_guard<std::mutex> lock(mu);
      for (int32_t i = 0; i < n; ++i) {
        const auto k = static_cast<size_t>(i);
        if (!info[k].valid_data) continue;
        last_master.valid = true;
        last_master.t_sample_ns = s[k].t_sample_ns;
        static_assert(sizeof s[k].controls / sizeof s[k].controls[0] == kernel::kFieldCount,
                      "master_state.idl controls[] must hold every kernel::Field");
        for (size_t j = 0; j < last_master.controls.size(); ++j) last_master.controls[j] = s[k].controls[j];
        static_assert(sizeof s[k].weapons.flights / sizeof s[k].weapons.flights[0] == WatchMaster{}.flights.size(),
                      "WatchMaster::flights holds weapons_readout.idl flights[]");
        const auto& w = s[k].weapons;
        last_master.flights_shown = std::min<size_t>(w.flights_shown, last_master.flights.size());
        for (size_t j = 0; j < last_master.flights.size(); ++j) {
          const auto& f = w.flights[j];
          last_master.flights[j] = {f.site, f.application, f.entity, f.kind, f.north_m, f.east_m, f.up_m, f.heading_deg,
                                    f.speed_kn};
        }
        note_flights();
        ++counts.master;
      }
    }
    {
      std::array<RemoteEntityMsg, kBatch> s{};
      std::array<void*, kBatch> p{};
      std::array<dds_sample_info_t, kBatch> info{};
      for (size_t i = 0; i < p.size(); ++i) p[i] = &s[i];
      const dds_return_t n = dds_take(remotes, p.data(), info.data(), kBatch, kBatch);
      std::lock_guard<std::mutex> lock(mu);
      for (int32_t i = 0; i < n; ++i) {
        const auto k = static_cast<size_t>(i);
        const RemoteEntityMsg& m = s[k];
        const auto key = std::make_tuple(m.site, m.application, m.entity);
        if (!info[k].valid_data || info[k].instance_state != DDS_IST_ALIVE) {
          // Key fields of an invalid sample are filled by Cyclone (dds_take returns the key).
          if (entities.erase(key) > 0) ++counts.disposed;
          continue;
        }
        WatchEntity e;
        e.site = m.site;
        e.application = m.application;
        e.entity = m.entity;
        e.t_sample_ns = m.t_sample_ns;
        e.kind = m.entity_kind;
        e.domain = m.entity_domain;
        e.category = m.entity_category;
        e.force_id = m.force_id;
        for (size_t j = 0; j < 3; ++j) e.pos_ned_m[j] = m.pos_ned_m[j];
        e.heading_rad = m.heading_rad;
        e.pitch_rad = m.pitch_rad;
        e.roll_rad = m.roll_rad;
        // Marking from the wire: printable ASCII only, NUL-terminated.
        for (size_t j = 0; j < 11; ++j) {
          const auto c = static_cast<unsigned char>(m.marking[j]);
          if (c == 0) break;
          e.marking[j] = c >= 0x20 && c <= 0x7e ? static_cast<char>(c) : '?';
        }
        entities[key] = e;
        ++counts.entity;
      }
    }
  }

  void run() {
    while (!stop.load(std::memory_order_acquire)) {
      (void)dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(100));
      take();
    }
  }
};

Watcher::Watcher(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Watcher::~Watcher() {
  impl_->stop.store(true, std::memory_order_release);
  if (impl_->waitset > 0) (void)dds_waitset_set_trigger(impl_->waitset, true);
  if (impl_->thread.joinable()) impl_->thread.join();
  if (impl_->waitset > 0) (void)dds_delete(impl_->waitset);
}

std::unique_ptr<Watcher> Watcher::create(uint32_t domain_id, std::string& error) {
  auto impl = std::make_unique<Impl>();
  impl->pp = Participant::create(domain_id, error);
  if (!impl->pp) return nullptr;
  impl->vehicle = impl->pp->reader(Topic::kVehicleState, error);
  if (impl->vehicle == 0) return nullptr;
  impl->master = impl->pp->reader(Topic::kMasterState, error);
  if (impl->master == 0) return nullptr;
  impl->remotes = impl->pp->reader(Topic::kRemoteEntities, error);
  if (impl->remotes == 0) return nullptr;
  impl->waitset = dds_create_waitset(impl->pp->handle());
  if (impl->waitset < 0) {
    error = "dds: cannot create a waitset: " + retcode_text(impl->waitset);
    return nullptr;
  }
  for (dds_entity_t r : {impl->vehicle, impl->master, impl->remotes}) {
    const dds_entity_t rc = dds_create_readcondition(r, DDS_ANY_STATE);
    if (rc < 0 || dds_waitset_attach(impl->waitset, rc, r) != DDS_RETCODE_OK) {
      error = "dds: cannot attach a read condition to the waitset";
      return nullptr;
    }
  }
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->run(); });
  return std::unique_ptr<Watcher>(new Watcher(std::move(impl)));
}

std::vector<WatchVehicle> Watcher::vehicle_history() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return {impl_->history.begin(), impl_->history.end()};
}

std::vector<WatchEntity> Watcher::entities() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  std::vector<WatchEntity> out;
  out.reserve(impl_->entities.size());
  for (const auto& [k, e] : impl_->entities) out.push_back(e);
  return out;
}

WatchMaster Watcher::master() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->last_master;
}

std::vector<WatchFlightTrack> Watcher::flight_tracks() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  std::vector<WatchFlightTrack> out;
  out.reserve(impl_->flights.size());
  for (const auto& [k, t] : impl_->flights) out.push_back(t);
  return out;
}

WatchCounts Watcher::counts() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->counts;
}

}  // namespace keel::net::dds
