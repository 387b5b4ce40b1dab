// The crew configuration: embedded default, overrides, key file loading, errors.
#include <CppUTest/TestHarness.h>

#include <fstream>

#include "config/crew_config.hpp"
#include "config/key_file.hpp"
#include "tests/crew/crew_test_support.hpp"

using namespace keel;
using namespace keel::kernel::crew;
using keel::config::write_key_file;

TEST_GROUP(CrewConfig) {
  TempDir dir;
  config::Diagnostics diag;
  config::FileBundle files;
  CrewConfig read(const std::string& overrides) {
    auto doc = config::Document::parse_text("[crew]\n" + overrides, "test.toml", diag);
    auto root = doc->root();
    auto t = root.table("crew");
    return read_crew_config(&*t, files, diag);
  }
};

TEST(CrewConfig, EmbeddedDefaultIsValid) {
  CrewConfig c = read_crew_config(nullptr, files, diag);
  CHECK_TEXT(diag.ok(), diag.text().c_str());
  CHECK_FALSE(c.bench_mode);
  CHECK(c.scenario_roles == RoleSet::all());
  DOUBLES_EQUAL(1.0, c.heartbeat_timeout_s, 0);
  STRCMP_CONTAINS("/.config/keel/crew-keys.toml", c.keys_path.c_str());
}

TEST(CrewConfig, KeysOverrideLoadsTheKeyFile) {
  const std::string p = dir.path + "/k.toml";
  std::string err;
  CHECK_TRUE(write_key_file(p, test_keys({1, 2}), err));
  CrewConfig c = read("keys = \"" + p + "\"\nbench_mode = true\n");
  CHECK_TEXT(diag.ok(), diag.text().c_str());
  CHECK_TRUE(c.keys_loaded);
  LONGS_EQUAL(2, c.keys.size());
  CHECK_TRUE(c.bench_mode);
  CHECK_FALSE(c.warnings.empty());  // bench mode is announced
}

TEST(CrewConfig, MissingKeyFileIsAWarningNotAnError) {
  CrewConfig c = read("keys = \"" + dir.path + "/none.toml\"\n");
  CHECK_TEXT(diag.ok(), diag.text().c_str());
  CHECK_FALSE(c.keys_loaded);
  LONGS_EQUAL(1, c.warnings.size());
  STRCMP_CONTAINS("keel keygen", c.warnings[0].c_str());
}

TEST(CrewConfig, ErrorsNameTheFileAndKey) {
  const std::string p = dir.path + "/crew.toml";
  {
    std::ofstream f(p);
    f << "keys = \"\"\nheartbeat_timeout_s = 0.01\nscenario_roles = [\"helmsman\", \"sonar\"]\n"
         "[autohelm]\nyaw_sign = 0.5\nbogus = 1\n";
  }
  (void)read("file = \"" + p + "\"\n");
  CHECK_FALSE(diag.ok());
  const std::string t = diag.text();
  STRCMP_CONTAINS("crew.toml:2", t.c_str());
  STRCMP_CONTAINS("heartbeat_timeout_s", t.c_str());
  STRCMP_CONTAINS("sonar", t.c_str());
  STRCMP_CONTAINS("yaw_sign", t.c_str());
  STRCMP_CONTAINS("bogus", t.c_str());
}
