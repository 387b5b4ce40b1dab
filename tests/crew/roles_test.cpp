// The role and authority tables: every field owned by exactly one role, the issue's
// allocation of fields to roles, and the range rules.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <limits>

#include "kernel/crew/roles.hpp"

using namespace keel::kernel;
using namespace keel::kernel::crew;

TEST_GROUP(CrewRoles){};

TEST(CrewRoles, EveryFieldOwnedByExactlyOneRole) {
  int owners[kFieldCount] = {};
  for (const auto& ri : kRoles) {
    const uint64_t m = fields_of(ri.role);
    for (size_t f = 0; f < kFieldCount; ++f) owners[f] += (m >> f) & 1u ? 1 : 0;
  }
  for (size_t f = 0; f < kFieldCount; ++f) {
    CHECK_EQUAL_TEXT(1, owners[f], std::string(kFields[f].name).c_str());
  }
}

TEST(CrewRoles, IssueAllocationOfFields) {
  for (auto f : {Field::kRudderDeg, Field::kSternPlanesDeg, Field::kFairwaterPlanesDeg, Field::kEot, Field::kRpm}) {
    CHECK(owner(f) == Role::kHelmsman);
  }
  for (auto f : {Field::kOrderedCourseDeg, Field::kOrderedDepthM, Field::kOrderedSpeedKn, Field::kMbtVentFwd,
                 Field::kMbtVentAft, Field::kBlow, Field::kPeriscope, Field::kPeriscopeAzimuthDeg,
                 Field::kPeriscopeElevationDeg, Field::kPeriscopeMark, Field::kAutohelm}) {
    CHECK(owner(f) == Role::kOod);
  }
  for (auto f : {Field::kTube, Field::kTorpedoCourseDeg, Field::kTorpedoDepthM, Field::kTorpedoSpeedKn,
                 Field::kTorpedoFire, Field::kTomahawkMission, Field::kTomahawkLaunch, Field::kHarpoonBearingDeg,
                 Field::kHarpoonLaunch}) {
    CHECK(owner(f) == Role::kWeapons);
  }
}

TEST(CrewRoles, NamesRoundTrip) {
  for (const auto& ri : kRoles) {
    auto r = role_by_name(ri.name);
    CHECK_TRUE(r.has_value());
    CHECK(*r == ri.role);
    CHECK(role_from_wire(static_cast<uint8_t>(ri.role)) == ri.role);
  }
  CHECK_FALSE(role_by_name("sonar").has_value());
  CHECK_FALSE(role_from_wire(kNoRole).has_value());
}

TEST(CrewRoles, RoleSetOps) {
  RoleSet s;
  CHECK_TRUE(s.empty());
  s.add(Role::kOod);
  s.add(Role::kWeapons);
  CHECK_TRUE(s.has(Role::kOod));
  CHECK_FALSE(s.has(Role::kHelmsman));
  LONGS_EQUAL(2, s.size());
  s.remove(Role::kOod);
  LONGS_EQUAL(1, s.size());
  LONGS_EQUAL(static_cast<int>(kRoleCount), RoleSet::all().size());
}

TEST(CrewRoles, RangeRulesClampRefuseWrap) {
  double out = -1;
  CHECK(apply_range(Field::kRudderDeg, 45, out) == RangeOutcome::kClamped);
  DOUBLES_EQUAL(30, out, 0);
  CHECK(apply_range(Field::kRudderDeg, -12.5, out) == RangeOutcome::kInRange);
  DOUBLES_EQUAL(-12.5, out, 0);
  CHECK(apply_range(Field::kOrderedDepthM, 500, out) == RangeOutcome::kRefused);
  CHECK(apply_range(Field::kOrderedCourseDeg, 370, out) == RangeOutcome::kInRange);
  DOUBLES_EQUAL(10, out, 1e-12);
  CHECK(apply_range(Field::kOrderedCourseDeg, -90, out) == RangeOutcome::kInRange);
  DOUBLES_EQUAL(270, out, 1e-12);
  CHECK(apply_range(Field::kOrderedCourseDeg, 360, out) == RangeOutcome::kInRange);
  DOUBLES_EQUAL(0, out, 0);
  CHECK(apply_range(Field::kEot, 9, out) == RangeOutcome::kRefused);
  CHECK(apply_range(Field::kEot, 2.5, out) == RangeOutcome::kRefused);
  CHECK(apply_range(Field::kEot, 3, out) == RangeOutcome::kInRange);
  CHECK(apply_range(Field::kBlow, 1, out) == RangeOutcome::kInRange);
  CHECK(apply_range(Field::kBlow, 2, out) == RangeOutcome::kRefused);
  CHECK(apply_range(Field::kRudderDeg, std::numeric_limits<double>::quiet_NaN(), out) == RangeOutcome::kRefused);
  CHECK(apply_range(Field::kOrderedCourseDeg, std::numeric_limits<double>::infinity(), out) == RangeOutcome::kRefused);
}

// Issue 15 item 7: an authenticated OOD ordering a course of -1e250 was accepted (the wrap
// cast it to int64_t: undefined behaviour, and the autohelm steered hard over). Angles
// beyond ten turns are refused before any wrap; ten turns still wrap.
TEST(CrewRoles, AbsurdAnglesAreRefusedBeforeTheWrap) {
  for (Field f : {Field::kOrderedCourseDeg, Field::kPeriscopeAzimuthDeg, Field::kTorpedoCourseDeg,
                  Field::kHarpoonBearingDeg}) {
    for (double v : {-1e250, 1e250, -1e300, 1e19, -9.3e18, 3600.5, -3600.001}) {
      double out = -1;
      CHECK_TEXT(apply_range(f, v, out) == RangeOutcome::kRefused, keel::kernel::info(f).name.data());
      DOUBLES_EQUAL(-1, out, 0);  // nothing written
    }
    double out = -1;
    CHECK(apply_range(f, 3600, out) == RangeOutcome::kInRange);
    DOUBLES_EQUAL(0, out, 0);
    CHECK(apply_range(f, -3600, out) == RangeOutcome::kInRange);
    DOUBLES_EQUAL(0, out, 0);
    CHECK(apply_range(f, -3599.5, out) == RangeOutcome::kInRange);
    DOUBLES_EQUAL(0.5, out, 1e-9);
  }
  // Non-number fields: an absurd value is refused before it is converted to an integer.
  for (double v : {1e250, -1e250, 9.3e18, -9.3e18}) {
    double out = -1;
    CHECK(apply_range(Field::kEot, v, out) == RangeOutcome::kRefused);
    CHECK(apply_range(Field::kBlow, v, out) == RangeOutcome::kRefused);
    DOUBLES_EQUAL(-1, out, 0);
  }
}
