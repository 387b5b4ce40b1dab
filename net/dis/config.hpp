// DIS configuration: the [dis] section of config/keel.toml (read in app/run_config.cpp).
// Plain data with the defaults of the embedded configuration; see net/dis/README.md for the
// meaning of every key and docs/decisions/dis-001-heartbeat-timeout.md for the timing.
#pragma once

#include <cstdint>
#include <string>

#include "net/dis/pdu.hpp"

namespace keel::net::dis {

enum class TransportMode : uint8_t { kUnicast = 0, kBroadcast = 1, kMulticast = 2 };

struct Endpoint {
  uint32_t ipv4 = 0x7F000001;  // host byte order
  uint16_t port = 3000;
};

struct DisConfig {
  bool enabled = true;
  uint8_t version = 7;  // 6 or 7
  uint8_t exercise = 1;
  EntityId id{1, 3101, 1};
  uint8_t force_id = 1;  // friendly
  EntityType type{1, 4, 225, 3, 0, 0, 0};      // US SSN (nuclear attack, torpedo), generic
  EntityType alt_type{1, 4, 225, 3, 0, 0, 0};
  std::string marking = "KEEL";
  uint32_t capabilities = 0;
  bool lights_when_surfaced = true;  // appearance bit 12 (running lights) while surfaced

  uint8_t dr_algorithm = 4;  // DRM(R,V,W)
  double position_threshold_m = 1.0;
  double orientation_threshold_rad = 3.0 * 3.14159265358979323846 / 180.0;
  double heartbeat_s = 5.0;
  double timeout_multiplier = 2.4;  // remote entities dropped after multiplier x heartbeat
  uint32_t remote_capacity = 10'000;
  uint32_t max_pdus_per_tick = 1024;  // drain bound: a flood waits in the ring (then drops)
  // Simulation management (Stop/Freeze, Start/Resume) is honoured only from the configured
  // simulation manager ([dis] simulation_manager = [site, application]; application 65535:
  // any application of that site). Unset: every such PDU is refused (dis.siman_refused).
  bool siman_manager_set = false;
  uint16_t siman_site = 0;
  uint16_t siman_application = 0;
  // Out-of-order filter (entity_table.hpp): a PDU behind an entity's last accepted one is
  // taken anyway once resync_s has passed with no accepted update, or when it is the
  // resync_updates-th consecutive PDU of a consistent earlier timeline (a restarted peer,
  // or one forged PDU far ahead).
  double resync_s = 1.0;
  uint32_t resync_updates = 3;

  TransportMode mode = TransportMode::kUnicast;
  Endpoint destination{0x7F000001, 3000};
  Endpoint listen{0x7F000001, 3000};
  uint32_t interface_ipv4 = 0;  // multicast interface (0 = kernel's choice); host order
  uint8_t ttl = 1;
  bool multicast_loop = true;
};

// "a.b.c.d:port" -> Endpoint; false when malformed (numeric IPv4 only).
[[nodiscard]] bool parse_endpoint(const std::string& text, Endpoint& out);
[[nodiscard]] bool parse_ipv4(const std::string& text, uint32_t& out);
[[nodiscard]] std::string format_endpoint(const Endpoint& e);

}  // namespace keel::net::dis
