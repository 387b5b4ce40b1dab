// Internal to net/dds: DDS samples as JSON (keel-listen's output format).
#pragma once

#include <nlohmann/json.hpp>

#include "net/dds/cdds.hpp"

namespace keel::net::dds {

nlohmann::ordered_json to_json(const VehicleStateMsg& m);
nlohmann::ordered_json to_json(const MasterStateMsg& m);
nlohmann::ordered_json to_json(const RemoteEntityMsg& m);
nlohmann::ordered_json to_json(const ControlInputMsg& m);
nlohmann::ordered_json to_json(const KernelHealthMsg& m);
nlohmann::ordered_json to_json(const SonarWaterfallMsg& m);

// A disposed (or unregistered) instance: {"disposed": true, <key fields>} for keyed topics
// (remote_entities), {"disposed": true} otherwise. Never the sample's (zeroed) data fields.
nlohmann::ordered_json disposal_json(const RemoteEntityMsg& key, bool disposed);
template <typename Msg>
nlohmann::ordered_json disposal_json(const Msg& /*key*/, bool disposed) {
  nlohmann::ordered_json j;
  j[disposed ? "disposed" : "unregistered"] = true;
  return j;
}

}  // namespace keel::net::dds
