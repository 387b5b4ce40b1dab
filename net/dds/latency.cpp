#include "net/dds/latency.hpp"

#include <chrono>
#include <ctime>

#include "net/dds/participant.hpp"

namespace keel::net::dds {

LatencyResult receive_vehicle_state_latency(uint32_t domain_id, uint64_t count, double timeout_s) {
  LatencyResult res;
  auto pp = Participant::create(domain_id, res.error);
  if (!pp) return res;
  const dds_entity_t reader = pp->reader(Topic::kVehicleState, res.error, 64);
  if (reader == 0) return res;
  const dds_entity_t ws = dds_create_waitset(pp->handle());
  const dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  if (ws < 0 || rc < 0 || dds_waitset_attach(ws, rc, reader) != DDS_RETCODE_OK) {
    res.error = "dds: cannot set up a waitset for rt/keel/vehicle_state";
    return res;
  }
  res.one_way_ns.reserve(count);
  res.write_to_take_ns.reserve(count);
  const auto t0 = std::chrono::steady_clock::now();
  VehicleStateMsg m{};
  void* p = &m;
  dds_sample_info_t si{};
  while (res.one_way_ns.size() < count &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    (void)dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
    while (dds_take(reader, &p, &si, 1, 1) == 1) {
      timespec ts{};
      clock_gettime(CLOCK_MONOTONIC, &ts);
      const int64_t now = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
      const dds_time_t now_rt = dds_time();
      if (si.valid_data && res.one_way_ns.size() < count) {
        res.one_way_ns.push_back(now - m.t_sample_ns);
        res.write_to_take_ns.push_back(now_rt - si.source_timestamp);
      }
    }
  }
  return res;
}

uint64_t publish_vehicle_state_raw(uint32_t domain_id, double rate_hz, double duration_s, std::string& error) {
  auto pp = Participant::create(domain_id, error);
  if (!pp) return 0;
  const dds_entity_t writer = pp->writer(Topic::kVehicleState, error);
  if (writer == 0) return 0;
  const auto period_ns = static_cast<int64_t>(1e9 / rate_hz);
  const auto n = static_cast<uint64_t>(duration_s * rate_hz);
  VehicleStateMsg m{};
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  uint64_t written = 0;
  for (uint64_t i = 0; i < n; ++i) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) != 0) {
    }
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    m.t_sample_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    m.tick = i;
    if (dds_write(writer, &m) == DDS_RETCODE_OK) ++written;
  }
  return written;
}

}  // namespace keel::net::dds
