// Units accepted in Keel configuration files and their conversion to SI.
// Contract: configuration files declare a unit for every dimensional value; the
// loader converts once, at start-up, to SI. Nothing after configure sees British units.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace keel::config {

enum class Dimension : int {
  kNone = 0,         // dimensionless ("1")
  kLength = 1,       // m
  kMass = 2,         // kg
  kForce = 3,        // N
  kTime = 4,         // s
  kSpeed = 5,        // m/s
  kAngle = 6,        // rad
  kAngularRate = 7,  // rad/s
  kDensity = 8,      // kg/m^3
  kInertia = 9,      // kg m^2
  kAcceleration = 10,// m/s^2
  kVolume = 11,      // m^3
  kVolumeRate = 12,  // m^3/s
  kPressure = 13,    // Pa
  kRotationRate = 14,// rpm (shaft speed, kept in rpm: the appendices define speed_per_rpm)
  kSpeedPerRpm = 15, // (m/s)/rpm
  kFrequency = 16,   // Hz
  kFraction = 17,    // 0..1 per second rates etc. are written as "1/s"
  kPerSecond = 18,   // 1/s
  kDecibel = 19,     // dB (a level: sonar source, noise, loss; its reference named in `source`)
  kAttenuation = 20, // dB/m (absorption)
};

struct UnitInfo {
  Dimension dimension;
  double to_si;  // multiply a value in this unit by to_si to get SI
};

// Look up a unit string ("ft", "m", "lb", "slug*ft^2", ...). nullopt when unknown.
[[nodiscard]] std::optional<UnitInfo> find_unit(std::string_view unit) noexcept;

// The SI unit name of a dimension, for messages ("m", "kg m^2").
[[nodiscard]] std::string_view si_name(Dimension d) noexcept;

// The units accepted for a dimension, comma-separated, for messages.
[[nodiscard]] std::string accepted_units(Dimension d);

}  // namespace keel::config
