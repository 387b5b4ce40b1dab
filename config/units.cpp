#include "config/units.hpp"

#include <array>
#include <string>

namespace keel::config {
namespace {

constexpr double kFt = 0.3048;
constexpr double kIn = 0.0254;
constexpr double kLbf = 4.4482216152605;  // pound-force in N
constexpr double kSlug = 14.593902937206;  // slug in kg
constexpr double kPi = 3.14159265358979323846;

struct Entry {
  std::string_view name;
  UnitInfo info;
};

constexpr std::array kUnits{
    Entry{"1", {Dimension::kNone, 1.0}},
    Entry{"m", {Dimension::kLength, 1.0}},
    Entry{"ft", {Dimension::kLength, kFt}},
    Entry{"in", {Dimension::kLength, kIn}},
    Entry{"kg", {Dimension::kMass, 1.0}},
    Entry{"slug", {Dimension::kMass, kSlug}},
    Entry{"N", {Dimension::kForce, 1.0}},
    Entry{"lbf", {Dimension::kForce, kLbf}},
    Entry{"lb", {Dimension::kForce, kLbf}},  // the appendices' "lb" is pound-force (weight)
    Entry{"s", {Dimension::kTime, 1.0}},
    Entry{"ms", {Dimension::kTime, 1e-3}},
    Entry{"min", {Dimension::kTime, 60.0}},
    Entry{"m/s", {Dimension::kSpeed, 1.0}},
    Entry{"ft/s", {Dimension::kSpeed, kFt}},
    Entry{"kn", {Dimension::kSpeed, 1852.0 / 3600.0}},
    Entry{"rad", {Dimension::kAngle, 1.0}},
    Entry{"deg", {Dimension::kAngle, kPi / 180.0}},
    Entry{"rad/s", {Dimension::kAngularRate, 1.0}},
    Entry{"deg/s", {Dimension::kAngularRate, kPi / 180.0}},
    Entry{"kg/m^3", {Dimension::kDensity, 1.0}},
    Entry{"slug/ft^3", {Dimension::kDensity, kSlug / (kFt * kFt * kFt)}},
    Entry{"kg*m^2", {Dimension::kInertia, 1.0}},
    Entry{"slug*ft^2", {Dimension::kInertia, kSlug * kFt * kFt}},
    Entry{"lbf*ft*s^2", {Dimension::kInertia, kLbf * kFt}},  // lb-ft-sec^2 of the appendices
    Entry{"m/s^2", {Dimension::kAcceleration, 1.0}},
    Entry{"ft/s^2", {Dimension::kAcceleration, kFt}},
    Entry{"m^3", {Dimension::kVolume, 1.0}},
    Entry{"ft^3", {Dimension::kVolume, kFt * kFt * kFt}},
    Entry{"m^3/s", {Dimension::kVolumeRate, 1.0}},
    Entry{"ft^3/s", {Dimension::kVolumeRate, kFt * kFt * kFt}},
    Entry{"Pa", {Dimension::kPressure, 1.0}},
    Entry{"kPa", {Dimension::kPressure, 1e3}},
    Entry{"bar", {Dimension::kPressure, 1e5}},
    Entry{"psi", {Dimension::kPressure, kLbf / (kIn * kIn)}},
    Entry{"rpm", {Dimension::kRotationRate, 1.0}},
    Entry{"(m/s)/rpm", {Dimension::kSpeedPerRpm, 1.0}},
    Entry{"(ft/s)/rpm", {Dimension::kSpeedPerRpm, kFt}},
    Entry{"Hz", {Dimension::kFrequency, 1.0}},
    Entry{"1/s", {Dimension::kPerSecond, 1.0}},
    Entry{"1/min", {Dimension::kPerSecond, 1.0 / 60.0}},
    Entry{"km", {Dimension::kLength, 1000.0}},
    Entry{"nmi", {Dimension::kLength, 1852.0}},
    Entry{"mrad", {Dimension::kAngle, 1e-3}},
    Entry{"arcmin", {Dimension::kAngle, kPi / 180.0 / 60.0}},
    Entry{"dB", {Dimension::kDecibel, 1.0}},
    Entry{"dB/m", {Dimension::kAttenuation, 1.0}},
    Entry{"dB/km", {Dimension::kAttenuation, 1e-3}},
};

}  // namespace

std::optional<UnitInfo> find_unit(std::string_view unit) noexcept {
  for (const auto& e : kUnits) {
    if (e.name == unit) return e.info;
  }
  return std::nullopt;
}

std::string_view si_name(Dimension d) noexcept {
  for (const auto& e : kUnits) {
    if (e.info.dimension == d && e.info.to_si == 1.0) return e.name;
  }
  return "?";
}

std::string accepted_units(Dimension d) {
  std::string out;
  for (const auto& e : kUnits) {
    if (e.info.dimension != d) continue;
    if (!out.empty()) out += ", ";
    out += e.name;
  }
  return out;
}

}  // namespace keel::config
