// hal/realtime: host_interference() finds the host services that delay a real-time
// process's wake-ups (DAMON sampling physical memory) in a sysfs tree, and nothing else.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hal/realtime.hpp"

using namespace keel;
namespace fs = std::filesystem;

namespace {

// A sysfs tree under a fresh temporary directory, shaped like the kernel's DAMON admin
// interface (Documentation/admin-guide/mm/damon/usage.rst).
struct FakeSysfs {
  FakeSysfs() {
    char tmpl[] = "/tmp/keel-host-test.XXXXXX";
    root = mkdtemp(tmpl);
  }
  ~FakeSysfs() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  void put(const std::string& rel, const std::string& text) {
    const fs::path p = fs::path(root) / "kernel/mm/damon/admin/kdamonds" / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text << '\n';
  }
  // A kdamond `n` in `state` with one context of `ops`, sampling every `sample_us`.
  void kdamond(int n, const std::string& state, const std::string& ops,
               const std::string& sample_us, const std::vector<std::string>& actions) {
    const std::string k = std::to_string(n);
    put(k + "/state", state);
    put(k + "/contexts/0/operations", ops);
    put(k + "/contexts/0/monitoring_attrs/intervals/sample_us", sample_us);
    for (size_t i = 0; i < actions.size(); ++i)
      put(k + "/contexts/0/schemes/" + std::to_string(i) + "/action", actions[i]);
  }
  std::string root;
};

}  // namespace

TEST_GROUP(HostInterference){};

TEST(HostInterference, ARunningPhysicalMemoryKdamondIsReportedWithItsPeriodAndSchemes) {
  FakeSysfs s;
  s.kdamond(0, "on", "paddr", "500000", {"pageout"});
  const auto found = hal::host_interference(s.root);
  LONGS_EQUAL(1, found.size());
  STRCMP_EQUAL("DAMON kdamond 0 samples physical memory every 500 ms (schemes: pageout)",
               found[0].c_str());
  hal::RealtimeResult r;
  r.host_interference = found;
  CHECK(r.host_warning().find("DAMON kdamond 0") != std::string::npos);
  CHECK(r.warning().empty());  // nothing was refused: the refusal line stays silent
}

TEST(HostInterference, AStoppedKdamondOrOneWatchingAProcessIsNotReported) {
  FakeSysfs s;
  s.kdamond(0, "off", "paddr", "500000", {"pageout"});
  s.kdamond(1, "on", "vaddr", "5000", {});  // monitors its target processes only
  CHECK(hal::host_interference(s.root).empty());
  CHECK(hal::RealtimeResult{}.host_warning().empty());
}

TEST(HostInterference, NoDamonInterfaceIsNoInterference) {
  FakeSysfs s;
  CHECK(hal::host_interference(s.root).empty());
  CHECK(hal::host_interference(s.root + "/does-not-exist").empty());
}

TEST(HostInterference, HostileValuesAreNotCopiedThrough) {
  FakeSysfs s;
  s.kdamond(3, "on", "paddr", "12x", {"page\"out{}", std::string(200, 'a')});
  s.put("not-a-number/state", "on");
  const auto found = hal::host_interference(s.root);
  LONGS_EQUAL(1, found.size());
  // The period does not parse: left out; the action with a quote and braces prints as "?";
  // the long one is cut at 64 characters.
  STRCMP_EQUAL(
      ("DAMON kdamond 3 samples physical memory (schemes: ?," + std::string(64, 'a') + ")").c_str(),
      found[0].c_str());
}

TEST(HostInterference, KdamondsAreReportedInNumericOrder) {
  FakeSysfs s;
  s.kdamond(10, "on", "paddr", "1000", {});
  s.kdamond(2, "on", "paddr", "2000", {});
  s.kdamond(4, "on", "paddr", "250", {});  // below a millisecond: in microseconds, not "0 ms"
  const auto found = hal::host_interference(s.root);
  LONGS_EQUAL(3, found.size());
  STRCMP_EQUAL("DAMON kdamond 2 samples physical memory every 2 ms", found[0].c_str());
  STRCMP_EQUAL("DAMON kdamond 4 samples physical memory every 250 us", found[1].c_str());
  STRCMP_EQUAL("DAMON kdamond 10 samples physical memory every 1 ms", found[2].c_str());
}
