// The [can] section of the run configuration (config/keel.toml), read at configure only.
//
// [can]
//   bus = ""                       # "" none | socketcan:IFACE | cannelloni:HOST:PORT[:LOCALPORT] | inproc
//   fd = true                      # CAN FD frames when the interface can (CAN_RAW_FD_FRAMES)
//   error_frames = true            # subscribe to error frames (bus state, bus-off)
//   timestamps = true              # kernel receive timestamps
//   filters = ["100/700", "200/600"]  # acceptance filters ID/MASK (hex, 11-bit); [] = all
//   tx_full_policy = "replace_same_id"  # replace_same_id | drop_oldest | drop_newest
//   restart_ms = 100               # bus-off: restart request / probe period
//   max_frames_per_tick = 2048     # drained into one tick at most
//   master_period_ms = 100         # master-state frames to the consoles, and on change
//   master_min_gap_ms = 20         #   ... but on change at most this often
//   freshness_window = 64          # classic 8-bit freshness: counters a frame may skip
//   log = ""                       # candump log of every frame in and out
//   replay = ""                    # candump log played in as console frames
// `keel run --can SPEC --can-log FILE --can-replay FILE` override bus, log and replay.
#pragma once

#include <string>

#include "config/toml_reader.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/can/can_port.hpp"
#include "panels_can/consoles_config.hpp"

namespace keel::app {

struct CanConfig {
  CanConfig() { bus_cfg.port.filters = {{0x100, 0x700, false}, {0x200, 0x600, false}}; }
  std::string bus;       // the spec as written ("" = no bus)
  hal::CanSpec spec;     // parsed
  hal::CanBusConfig bus_cfg;
  panels_can::ConsolesConfig consoles;
  std::string replay;    // candump log to play in
};

// Reads [can] into `out` (defaults for missing keys); errors name file:line: key.
void read_can_config(config::Table& t, CanConfig& out);

}  // namespace keel::app
