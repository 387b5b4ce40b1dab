// Vehicle files, their loader and the legacy UUVmodel.H importer.
#include <cstring>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "config/uuvmodel_import.hpp"
#include "config/vehicle_loader.hpp"

#include <CppUTest/TestHarness.h>

using namespace keel;

namespace {

std::string file_text(const std::string& path) {
  auto t = config::read_file(path);
  if (!t) FAIL(("cannot read " + path).c_str());
  return t ? *t : std::string{};
}

config::VehicleFile load_ok(const std::string& text, const std::string& name) {
  config::Diagnostics diag;
  auto vf = config::load_vehicle(text, name, diag);
  if (!vf) std::printf("\n%s\n", diag.text().c_str());
  CHECK(vf.has_value());
  return vf ? *vf : config::VehicleFile{};
}

// Loads `text` with `from` replaced by `to`; returns the diagnostics text.
std::string load_error(const std::string& base, const std::string& from, const std::string& to) {
  std::string text = base;
  const size_t at = text.find(from);
  if (at == std::string::npos) FAIL(("no \"" + from + "\" in the file").c_str());
  text.replace(at, from.size(), to);
  config::Diagnostics diag;
  auto vf = config::load_vehicle(text, "v.toml", diag);
  CHECK(!vf.has_value());
  return diag.text();
}

void check_contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) == std::string::npos) {
    std::printf("\n  expected \"%s\" in:\n%s\n", needle.c_str(), haystack.c_str());
  }
  CHECK(haystack.find(needle) != std::string::npos);
}

// Every number in the params, compared bit for bit; prints the table of differences.
void check_same_params(const dynamics::VehicleParams& a, const dynamics::VehicleParams& b,
                       const char* what) {
  int diffs = 0;
  auto cmp = [&](const char* name, double x, double y) {
    if (std::memcmp(&x, &y, sizeof x) != 0) {
      if (diffs++ == 0) std::printf("\n  %s: differences\n", what);
      std::printf("  %-28s %.17g vs %.17g\n", name, x, y);
    }
  };
  cmp("weight", a.weight_n, b.weight_n);
  cmp("buoyancy", a.buoyancy_n, b.buoyancy_n);
  cmp("L", a.length_m, b.length_m);
  cmp("g", a.g_mps2, b.g_mps2);
  cmp("rho", a.rho_kgpm3, b.rho_kgpm3);
  cmp("I_x", a.ix, b.ix);
  cmp("I_y", a.iy, b.iy);
  cmp("I_z", a.iz, b.iz);
  for (size_t i = 0; i < 3; ++i) {
    cmp("r_G", a.r_g_m[i], b.r_g_m[i]);
    cmp("r_B", a.r_b_m[i], b.r_b_m[i]);
  }
  cmp("x_rs", a.x_rs_m, b.x_rs_m);
  cmp("H", a.hull_height_m, b.hull_height_m);
  cmp("speed_per_rpm", a.speed_per_rpm_mps, b.speed_per_rpm_mps);
  cmp("MAX_RPM", a.max_rpm, b.max_rpm);
  for (const auto& ci : dynamics::kCoefficientInfo) cmp(ci.name.data(), a.c.*ci.member, b.c.*ci.member);
  LONGS_EQUAL(a.stations.count, b.stations.count);
  for (size_t i = 0; i < a.stations.count; ++i) {
    cmp("xx", a.stations.x_m[i], b.stations.x_m[i]);
    cmp("hh", a.stations.h_m[i], b.stations.h_m[i]);
    cmp("bb", a.stations.b_m[i], b.stations.b_m[i]);
  }
  cmp("tank fwd", a.tanks.fwd_capacity_n, b.tanks.fwd_capacity_n);
  cmp("tank x", a.tanks.fwd_x_m, b.tanks.fwd_x_m);
  cmp("blow rate", a.tanks.blow_rate_surface_per_s, b.tanks.blow_rate_surface_per_s);
  cmp("rudder limit", a.actuators.rudder_limit_rad, b.actuators.rudder_limit_rad);
  cmp("max_step", a.max_step_s, b.max_step_s);
  LONGS_EQUAL(0, diffs);
}

config::VehicleFile import(const std::string& h_path, const std::string& label) {
  config::Diagnostics diag;
  auto model = config::parse_uuvmodel(file_text(h_path), h_path, config::UuvBranch::kBritish, diag);
  std::string toml = config::uuvmodel_to_vehicle_toml(model, "imported", label, config::UuvBranch::kBritish, diag);
  if (!diag.ok()) std::printf("\n%s\n", diag.text().c_str());
  CHECK(diag.ok());
  return load_ok(toml, "imported.toml");
}

}  // namespace

TEST_GROUP(VehicleLoader){};

TEST(VehicleLoader, ShippedVehiclesLoadWithEveryValueSourced) {
  for (const char* path : {"config/vehicles/ssn.toml", "config/vehicles/ssn-appendix-b.toml",
                           "config/vehicles/suboff.toml"}) {
    const std::string text = file_text(path);
    auto vf = load_ok(text, path);
    // Every appendix coefficient is present with a non-empty source.
    for (const auto& ci : dynamics::kCoefficientInfo) {
      const std::regex re("\n" + std::string(ci.name) + " = \\{ value = [^,]+, unit = \"1\", source = \"[^\"]+\"");
      if (!std::regex_search(text, re)) std::printf("\n  %s: %s has no sourced value\n", path, ci.name.data());
      CHECK(std::regex_search(text, re));
    }
    CHECK(vf.params.stations.count == 25);
  }
}

TEST(VehicleLoader, SsnSiValuesAreTheAppendixBritishValuesConverted) {
  auto vf = load_ok(file_text("config/vehicles/ssn.toml"), "ssn.toml");
  const auto& p = vf.params;
  DOUBLES_EQUAL(360 * 0.3048, p.length_m, 1e-9);
  DOUBLES_EQUAL(6900.0 * 2000.0 * 4.4482216152605, p.weight_n, 1e-3);
  DOUBLES_EQUAL(3.0 * 0.3048, p.r_g_m[2], 1e-12);
  DOUBLES_EQUAL(33.333 / 200.0 * 0.3048, p.speed_per_rpm_mps, 1e-12);
  DOUBLES_EQUAL(-0.427 * 360 * 0.3048, p.x_rs_m, 1e-9);
  // Stations scaled to the SSN: 360 ft long, 32 ft high.
  DOUBLES_EQUAL(360 * 0.3048, p.stations.x_m[24] - p.stations.x_m[0], 1e-6);
  DOUBLES_EQUAL(32 * 0.3048, p.stations.h_m[12], 1e-9);
}

TEST(VehicleLoader, RejectsUnknownMissingWrongUnitNonFiniteAndImpossible) {
  const std::string base = file_text("config/vehicles/ssn.toml");
  std::string e = load_error(base, "\nH = {", "\nHH = {");
  check_contains(e, "v.toml:");
  check_contains(e, "appendix.HH: unknown key");
  check_contains(e, "appendix.H: missing");
  e = load_error(base, "L = { value = 360.0, unit = \"ft\"", "L = { value = 360.0, unit = \"lb\"");
  check_contains(e, "appendix.L: wrong unit \"lb\" (allowed: m, ft, in, km, nmi)");
  e = load_error(base, "L = { value = 360.0,", "L = { value = nan,");
  check_contains(e, "appendix.L:");
  e = load_error(base, "Weight = { value = 13800000.0,", "Weight = { value = -1.0,");
  check_contains(e, "appendix.Weight: ");
  check_contains(e, "out of range");
  e = load_error(base, "X_prop = { value = 0.0,", "X_prop = { value = 0.5,");
  check_contains(e, "appendix.X_prop: must be 0");
  e = load_error(base, "THRUSTERS = { value = 0.0,", "THRUSTERS = { value = 1.0,");
  check_contains(e, "appendix.THRUSTERS: cross-body thrusters are not modelled");
  e = load_error(base, "m = { value = 428917.7596817306,", "m = { value = 400000.0,");
  check_contains(e, "appendix.m: is not Weight / g");
  e = load_error(base, "cross_sections = { value = 25.0,", "cross_sections = { value = 24.0,");
  check_contains(e, "appendix.cross_sections: is 24 but [stations] has 25 entries");
  e = load_error(base, "I_y = { value = 6176075682.816, unit = \"lbf*ft*s^2\", source = \"",
                 "I_y = { value = 6176075682.816, unit = \"lbf*ft*s^2\", source = \"\", old = \"");
  check_contains(e, "appendix.I_y: unknown field \"old\"");
  check_contains(e, "appendix.I_y: missing source");
  // Stations out of order: swap the first two x values.
  const std::regex first_two("(xx = \\{[^\\[]*\\[)([^,]+), ([^,]+),");
  std::string swapped = std::regex_replace(base, first_two, "$1$3, $2,", std::regex_constants::format_first_only);
  config::Diagnostics diag;
  CHECK(!config::load_vehicle(swapped, "v.toml", diag).has_value());
  check_contains(diag.text(), "stations.xx: stations must increase strictly");
  // Lines are the lines of the file.
  e = load_error(base, "\nH = {", "\nHH = {");
  size_t line = 1;
  for (size_t i = 0; i < base.find("\nH = {") + 1; ++i) line += base[i] == '\n' ? 1u : 0u;
  check_contains(e, "v.toml:" + std::to_string(line) + ": appendix.HH: unknown key");
}

TEST(VehicleLoader, CorrectedSsnDiffersFromAppendixBOnlyInDocumentedKeys) {
  const std::string a = file_text("config/vehicles/ssn-appendix-b.toml");
  const std::string b = file_text("config/vehicles/ssn.toml");
  auto lines = [](const std::string& t) {
    std::map<std::string, std::string> m;
    size_t pos = 0;
    while (pos < t.size()) {
      size_t end = t.find('\n', pos);
      if (end == std::string::npos) end = t.size();
      const std::string l = t.substr(pos, end - pos);
      const size_t eq = l.find(" = ");
      if (eq != std::string::npos && l[0] != '#') m[l.substr(0, eq)] = l;
      pos = end + 1;
    }
    return m;
  };
  auto la = lines(a), lb = lines(b);
  const std::set<std::string> corrected{"name", "origin", "xx", "hh", "bb", "M_uu_delta_stern", "N_uu_delta_rs",
                                        "M_uw", "Z_uu_delta_b", "M_uu_delta_bow", "X_uu_delta_b_delta_b",
                                        "X_vr", "X_rr", "X_wq", "X_qq", "C_d0"};
  LONGS_EQUAL(la.size(), lb.size());
  for (const auto& [k, v] : la) {
    if (corrected.count(k)) {
      CHECK(lb[k] != v);
      check_contains(lb[k] + (k == "name" || k == "origin" ? std::string("Keel") : std::string{}), "Keel");
    } else {
      if (lb[k] != v) std::printf("\n  %s differs:\n  %s\n  %s\n", k.c_str(), v.c_str(), lb[k].c_str());
      CHECK(lb[k] == v);
    }
  }
}

TEST_GROUP(UuvImport){};

TEST(UuvImport, AppendixAReproducesSuboffToml) {
  auto imported = import("tests/dynamics/data/SUBOFFmodel.H", "Appendix A (SUBOFFmodel.H)");
  auto shipped = load_ok(file_text("config/vehicles/suboff.toml"), "suboff.toml");
  check_same_params(imported.params, shipped.params, "Appendix A vs suboff.toml");
}

TEST(UuvImport, AppendixBReproducesSsnAppendixBToml) {
  auto imported = import("tests/dynamics/data/SSNmodel.H", "Appendix B (SSNmodel.H)");
  auto shipped = load_ok(file_text("config/vehicles/ssn-appendix-b.toml"), "ssn-appendix-b.toml");
  check_same_params(imported.params, shipped.params, "Appendix B vs ssn-appendix-b.toml");
  // Appendix B reuses SUBOFF's 14.2917 ft station table and B_BX_TO_FEET 1.16667.
  const auto& st = shipped.params.stations;
  DOUBLES_EQUAL(14.2917 * 0.3048, st.x_m[24] - st.x_m[0], 1e-9);
  DOUBLES_EQUAL(1.16667 * 0.3048, st.h_m[12], 1e-12);
}

TEST(UuvImport, EvaluatesMacrosAndArithmeticAsTheLegacyCompilerDid) {
  config::Diagnostics diag;
  auto m = config::parse_uuvmodel(file_text("tests/dynamics/data/SSNmodel.H"), "SSNmodel.H",
                                  config::UuvBranch::kBritish, diag);
  CHECK(diag.ok());
  DOUBLES_EQUAL(6900.0 * 2000.0, m.find("Weight")->values[0], 0.0);
  DOUBLES_EQUAL(0.000060 * 0.5 * 1.94 * 360.0 * 360.0 * 360.0 * 360.0 * 360.0, m.find("I_x")->values[0], 1e-3);
  DOUBLES_EQUAL(-(-0.427 * 360.0) * -0.005603 / 2.0, m.find("M_uu_delta_stern")->values[0], 1e-15);
  DOUBLES_EQUAL(-2.02E-2 / 57.3, m.find("K_p")->values[0], 1e-18);
  DOUBLES_EQUAL((7.7143 - (20.4167 / 2.0)) * 14.2917 / 20.4167, m.find("xx")->values[12], 1e-15);
  DOUBLES_EQUAL(0.0, m.find("THRUSTERS")->values[0], 0.0);
  // The SI branch (guarded by the inverted "#ifndef SI") is SUBOFF's, and incomplete: it
  // defines no x_rs, so the legacy file does not even compile with it.
  config::Diagnostics d2;
  auto si = config::parse_uuvmodel(file_text("tests/dynamics/data/SSNmodel.H"), "SSNmodel.H",
                                   config::UuvBranch::kSi, d2);
  check_contains(d2.text(), "SSNmodel.H:311: M_uu_delta_stern: unknown name \"x_rs\"");
  DOUBLES_EQUAL(1556.2363 * 0.454, si.find("Weight")->values[0], 1e-9);
  DOUBLES_EQUAL(14.2917 * 0.3048, si.find("L")->values[0], 1e-12);
}

TEST(UuvImport, ErrorsNameTheLine) {
  config::Diagnostics diag;
  (void)config::parse_uuvmodel("const double a = 1.0;\nconst double b = a * c;\n#else\n", "x.H",
                               config::UuvBranch::kBritish, diag);
  check_contains(diag.text(), "x.H:2: b: unknown name \"c\"");
  check_contains(diag.text(), "x.H:3: #else without #if");
  config::Diagnostics d2;
  (void)config::parse_uuvmodel("#define F(x) (x * 2)\nconst double a = F(1, 2);\nwhat is this;\n", "y.H",
                               config::UuvBranch::kBritish, d2);
  check_contains(d2.text(), "y.H:2: a: macro F takes 1 argument(s)");
  check_contains(d2.text(), "y.H:3: not a definition");
}

// Regression (tools/fuzz/uuvmodel, issue 16): a byte that is not UTF-8 (or a control
// character) in a .H comment went raw into the written source strings, and the vehicle
// file was not valid TOML. Now it is escaped; well-formed UTF-8 is kept as it is.
TEST(UuvImport, StrayBytesInDefinitionsStillWriteAValidVehicleFile) {
  std::string h = file_text("tests/dynamics/data/SSNmodel.H");
  const size_t at = h.find("no longer used in new model");
  CHECK(at != std::string::npos);
  h.replace(at, 27, "no longer used in new mod\xff\xff\x01" "el \xc3\xa9 \xed\xa0\x80 \xf4\x90\x80\x80");
  config::Diagnostics diag;
  auto model = config::parse_uuvmodel(h, "stray.H", config::UuvBranch::kBritish, diag);
  const std::string toml =
      config::uuvmodel_to_vehicle_toml(model, "stray", "stray.H", config::UuvBranch::kBritish, diag);
  CHECK_TEXT(diag.ok(), diag.text().c_str());
  check_contains(toml, "new mod\\uFFFD\\uFFFD\\u0001el \xc3\xa9 \\uFFFD\\uFFFD\\uFFFD \\uFFFD\\uFFFD\\uFFFD\\uFFFD");
  (void)load_ok(toml, "stray.toml");
}

TEST_GROUP(VehicleSignRules){};

// Each sign rule names the key and the rule (docs/vehicle-schema.md, the sign table).
TEST(VehicleSignRules, ReversedRudderCoefficientIsRefusedNamingKeyAndRule) {
  const std::string base = file_text("config/vehicles/suboff.toml");
  std::string e = load_error(base, "N_uu_delta_rs = { value = 0.018", "N_uu_delta_rs = { value = -0.018");
  check_contains(e, "appendix.N_uu_delta_rs: rule right rudder yaws the bow to starboard");
  check_contains(e, "(it is -0.018");
  e = load_error(base, "Y_uu_delta_rs = { value = 0.0059", "Y_uu_delta_rs = { value = -0.0059");
  check_contains(e, "appendix.Y_uu_delta_rs: rule right rudder pushes the stern to port");
  e = load_error(base, "M_uu_delta_stern = { value = -0.017", "M_uu_delta_stern = { value = 0.017");
  check_contains(e, "appendix.M_uu_delta_stern: rule dive planes pitch the bow down");
  e = load_error(base, "Y_v_dot = { value = -0.016186", "Y_v_dot = { value = 0.016186");
  check_contains(e, "appendix.Y_v_dot: rule added-mass diagonals negative");
  e = load_error(base, "C_d0 = { value = 0.00778", "C_d0 = { value = -0.00778");
  check_contains(e, "appendix.C_d0: rule thrust forward");
}

TEST(VehicleSignRules, MassMatrixThatIsNotPositiveDefiniteIsRefused) {
  const std::string base = file_text("config/vehicles/suboff.toml");
  std::string text = base;
  for (auto [from, to] : {std::pair<std::string, std::string>{"Y_r_dot = { value = -0.000398", "Y_r_dot = { value = -0.05"},
                          {"N_v_dot = { value = -0.000396", "N_v_dot = { value = -0.05"}}) {
    const size_t at = text.find(from);
    CHECK(at != std::string::npos);
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  config::Diagnostics diag;
  CHECK(!config::load_vehicle(text, "v.toml", diag).has_value());
  check_contains(diag.text(), "appendix: rule mass matrix positive definite");
}

// A control-surface coefficient of a surface the vehicle lacks can never act: a warning
// naming the key (the file still loads).
TEST(VehicleSignRules, CoefficientThatCanNeverActIsWarnedNamingTheKey) {
  std::string text = file_text("config/vehicles/suboff.toml");
  const std::string from = "X_uu_delta_b_delta_b = { value = 0.0,";
  const size_t at = text.find(from);
  CHECK(at != std::string::npos);
  if (at != std::string::npos) text.replace(at, from.size(), "X_uu_delta_b_delta_b = { value = -0.004,");
  config::Diagnostics diag;
  CHECK(config::load_vehicle(text, "v.toml", diag).has_value());
  CHECK_EQUAL(1u, diag.warnings().size());
  if (!diag.warnings().empty()) {
    check_contains(diag.warnings()[0], "appendix.X_uu_delta_b_delta_b: warning: is -0.004 but can never act");
    check_contains(diag.warnings()[0], "no bow (fairwater) planes");
  }
  // The shipped vehicles have none.
  for (const char* path : {"config/vehicles/ssn.toml", "config/vehicles/ssn-appendix-b.toml",
                           "config/vehicles/suboff.toml"}) {
    config::Diagnostics d;
    CHECK(config::load_vehicle(file_text(path), path, d).has_value());
    CHECK_EQUAL(0u, d.warnings().size());
  }
}

TEST_GROUP(VehicleWakeTerms){};

// Healey & Lienard's propeller-wake (epsilon) terms load with [propeller] C_t1; without it,
// or with a bad C_t1, the file is refused naming file:line and key.
TEST(VehicleWakeTerms, WakeTermsNeedAValidCt1NamingTheLine) {
  const std::string base = file_text("config/vehicles/suboff.toml");
  const std::string from = "Z_qn = { value = 0.0,";
  std::string e = load_error(base, from, "Z_qn = { value = -0.0029,");
  size_t line = 1;
  for (size_t i = 0; i < base.find(from); ++i) line += base[i] == '\n' ? 1u : 0u;
  check_contains(e, "v.toml:" + std::to_string(line) +
                        ": appendix.Z_qn: is -0.0029, a propeller-wake (epsilon) term, but the file has no "
                        "[propeller] C_t1");
  std::string text = base;
  text.replace(text.find(from), from.size(), "Z_qn = { value = -0.0029,");
  const std::string good = "\n[propeller]\nC_t1 = { value = 0.11236, unit = \"1\", source = \"test\" }\n";
  auto vf = load_ok(text + good, "v.toml");
  DOUBLES_EQUAL(0.11236, vf.params.wake_ct1, 0.0);
  DOUBLES_EQUAL(-0.0029, vf.params.c.Z_qn, 0.0);
  CHECK(dynamics::has_wake_terms(vf.params.c));
  // Bad values of C_t1: 0 (epsilon divides by sqrt(C_t1 + 1) - 1), negative, not finite,
  // with a unit, missing.
  const std::string wake = text + good;
  size_t ct_line = 1;
  for (size_t i = 0; i < wake.find("C_t1 ="); ++i) ct_line += wake[i] == '\n' ? 1u : 0u;
  for (const char* bad : {"value = 0.0,", "value = -0.1,", "value = nan,", "value = 1e9,"}) {
    e = load_error(wake, "value = 0.11236,", bad);
    check_contains(e, "v.toml:" + std::to_string(ct_line) + ": propeller.C_t1:");
  }
  e = load_error(wake, "unit = \"1\", source = \"test\"", "unit = \"m\", source = \"test\"");
  check_contains(e, "propeller.C_t1: wrong unit");
  e = load_error(wake, "C_t1 = {", "Ct1 = {");
  check_contains(e, "propeller.Ct1: unknown key");
  check_contains(e, "propeller.C_t1: missing");
}

// C_t1 without wake terms, and a wake term with delta_s on a boat without stern planes,
// can never act: warnings naming the key.
TEST(VehicleWakeTerms, WakeSettingsThatCanNeverActAreWarned) {
  const std::string base = file_text("config/vehicles/suboff.toml");
  config::Diagnostics diag;
  CHECK(config::load_vehicle(base + "\n[propeller]\nC_t1 = { value = 0.1, unit = \"1\", source = \"t\" }\n",
                             "v.toml", diag)
            .has_value());
  CHECK_EQUAL(1u, diag.warnings().size());
  if (!diag.warnings().empty()) check_contains(diag.warnings()[0], "propeller.C_t1: warning: is 0.1 but can never act");
  // No stern planes (Z_uu_delta_s and M_uu_delta_stern 0): Z_dsn multiplies delta_s.
  std::string text = base;
  for (auto [from, to] : {std::pair<std::string, std::string>{"Z_dsn = { value = 0.0,", "Z_dsn = { value = -0.01,"},
                          {"Z_wn = { value = 0.0,", "Z_wn = { value = -0.005,"}}) {
    const size_t at = text.find(from);
    CHECK(at != std::string::npos);
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::regex zs("Z_uu_delta_s = \\{ value = [^,]+,");
  const std::regex ms("M_uu_delta_stern = \\{ value = [^,]+,");
  text = std::regex_replace(std::regex_replace(text, zs, "Z_uu_delta_s = { value = 0.0,"), ms,
                            "M_uu_delta_stern = { value = 0.0,");
  config::Diagnostics d2;
  CHECK_TEXT(config::load_vehicle(text + "\n[propeller]\nC_t1 = { value = 0.1, unit = \"1\", source = \"t\" }\n",
                             "v.toml", d2)
                 .has_value(),
             d2.text().c_str());
  bool named = false;
  for (const auto& w : d2.warnings()) {
    named = named || w.find("appendix.Z_dsn: warning: is -0.01 but can never act: the vehicle has no stern planes") !=
                         std::string::npos;
    CHECK(w.find("Z_wn") == std::string::npos);  // Z_wn has no delta_s: it acts
  }
  if (!named) std::printf("\n%s\n", d2.text().c_str());
  CHECK(named);
}
