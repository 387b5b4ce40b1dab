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

}  // namespace keel::net::dds
