// The [dds] section of config/keel.toml (read in app/run_config.cpp). No Cyclone types.
#pragma once

#include <cstdint>

namespace keel::net::dds {

// Where dds-pub runs (net/dds/bridge.hpp, "Where dds-pub runs").
enum class PublisherCpu : uint8_t {
  kKernel = 0,  // on the kernel thread's CPU, below it, released by the kernel's own deadline
  kAny = 1,     // wherever the scheduler puts it, woken by a futex every tick (a system call
                // and, across CPUs, an inter-processor interrupt on the kernel thread)
};

struct DdsConfig {
  bool enabled = true;              // publish and subscribe in `keel run` (live mode only)
  uint32_t domain_id = 0;           // DDS domain, 0..232
  double master_state_hz = 10.0;    // periodic master state (and on every change); 0: on change only
  double health_hz = 1.0;           // kernel health reports; 0: none
  uint32_t remote_entities_per_tick = 64;  // remote entity samples handed off per tick
  PublisherCpu publisher_cpu = PublisherCpu::kKernel;
  int kernel_cpu = -1;  // [realtime] cpu when the kernel thread is pinned: dds-pub starts there
};

}  // namespace keel::net::dds
