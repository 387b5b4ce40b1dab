// Publish-to-receive latency of rt/keel/vehicle_state between processes on one host, for
// the benchmark (tools/bench/dds_bench.sh): the publisher stamps t_sample_ns with
// CLOCK_MONOTONIC at hand-off (the kernel thread's emit); the receiver subtracts it from
// its own CLOCK_MONOTONIC at dds_take. Same host, same clock. Cyclone-free header.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace keel::net::dds {

struct LatencyResult {
  std::vector<int64_t> one_way_ns;  // in arrival order
  // Of each, the part from dds_write (the sample's source timestamp, CLOCK_REALTIME as
  // Cyclone stamps it) to dds_take (dds_time() there): what ddsperf's one-way measures;
  // one_way - this is the kernel thread's hand-off to dds-pub and dds-pub's wake-up.
  std::vector<int64_t> write_to_take_ns;
  std::string error;
};

// Receives `count` VehicleState samples (or until timeout_s) and returns their latencies.
LatencyResult receive_vehicle_state_latency(uint32_t domain_id, uint64_t count, double timeout_s);

// The Cyclone-only floor of the same stream: one thread writes VehicleState with Keel's
// writer (same type, same QoS) at `rate_hz` for `duration_s`, stamping t_sample_ns with
// CLOCK_MONOTONIC just before each dds_write; no kernel, no ring, no dds-pub hand-off.
// Returns the number of samples written (0 and `error` set when the writer cannot be made).
uint64_t publish_vehicle_state_raw(uint32_t domain_id, double rate_hz, double duration_s, std::string& error);

}  // namespace keel::net::dds
