// Keel's DDS topics: names (ROS 2 conventions), QoS, and the participant set-up every Keel
// process uses (keel, keel-listen, keel-panel, benchmarks). Cyclone-free.
//
// QoS (net/dds/README.md, docs/decisions/dds-001-qos-and-loopback.md):
//   vehicle_state    best effort, keep last 1, volatile        (50 Hz state: newest wins)
//   master_state     reliable, transient local, keep last 1    (late joiner complete at once)
//   remote_entities  reliable, keep last 1 per instance, volatile (keyed; disposals arrive)
//   control_input    reliable, keep last 16, volatile          (orders must not be lost;
//                    Keel's reader keeps all, at most 528, each writer at most 16
//                    samples admitted and not yet handed to the kernel: dds-001)
//   health           reliable, transient local, keep last 1    (1 Hz; a monitor sees the last)
//   sonar_waterfall  reliable, transient local, keep last 64 per instance (a display that
//                    joins late gets the last 64 rows of its bearing-time history at once)
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace keel::net::dds {

enum class Topic : uint8_t {
  kVehicleState = 0,
  kMasterState = 1,
  kRemoteEntities = 2,
  kControlInput = 3,
  kHealth = 4,
  kSonarWaterfall = 5,
};
inline constexpr size_t kTopicCount = 6;

struct TopicInfo {
  Topic topic;
  std::string_view short_name;  // keel-listen --topic
  std::string_view dds_name;    // DDS topic name (ROS 2: "rt/" + ROS topic name)
  std::string_view type_name;   // registered type name (ROS 2: pkg::msg::dds_::Type_)
};

inline constexpr std::array<TopicInfo, kTopicCount> kTopics{{
    {Topic::kVehicleState, "vehicle_state", "rt/keel/vehicle_state",
     "keel_msgs::msg::dds_::VehicleState_"},
    {Topic::kMasterState, "master_state", "rt/keel/master_state",
     "keel_msgs::msg::dds_::MasterState_"},
    {Topic::kRemoteEntities, "remote_entities", "rt/keel/remote_entities",
     "keel_msgs::msg::dds_::RemoteEntity_"},
    {Topic::kControlInput, "control_input", "rt/keel/control_input",
     "keel_msgs::msg::dds_::ControlInput_"},
    {Topic::kHealth, "health", "rt/keel/health", "keel_msgs::msg::dds_::KernelHealth_"},
    {Topic::kSonarWaterfall, "sonar_waterfall", "rt/keel/sonar_waterfall",
     "keel_msgs::msg::dds_::SonarWaterfall_"},
}};

constexpr const TopicInfo& info(Topic t) noexcept { return kTopics[static_cast<size_t>(t)]; }

constexpr std::optional<Topic> topic_by_name(std::string_view name) noexcept {
  for (const auto& t : kTopics) {
    if (t.short_name == name) return t.topic;
  }
  return std::nullopt;
}

// Where the Cyclone configuration came from, for the start-up line.
// CYCLONEDDS_URI set: Cyclone reads it (the user's choice). Unset: Keel creates the
// domain with the compiled-in copy of config/cyclonedds-loopback.xml, never Cyclone's
// default (which multicasts on the real interface).
[[nodiscard]] std::string_view config_source() noexcept;

}  // namespace keel::net::dds
