// keel-listen: subscribes to one of Keel's DDS topics and prints every sample as one JSON
// line on stdout (field names as in net/idl/*.idl), for people and for tests.
//   keel-listen --topic vehicle_state|master_state|remote_entities|health|control_input|
//                       sonar_waterfall
//               [--count N] [--timeout S] [--domain D]
// Exit codes: 0 the requested count arrived (or, without --count, the timeout ended a
// normal listen), 1 fewer than --count samples before the timeout, 2 usage, 4 DDS set-up
// failed. Uses CYCLONEDDS_URI when set, else the embedded loopback configuration.
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/cli.hpp"

#include "net/dds/listen.hpp"

namespace {
volatile bool g_stop = false;
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"keel-listen: print Keel's DDS samples as JSON lines"};
  std::string topic = "vehicle_state";
  keel::net::dds::ListenOptions opt;
  std::vector<std::string> names;
  std::string names_text;
  for (const auto& t : keel::net::dds::kTopics) {
    names.emplace_back(t.short_name);
    names_text += (names_text.empty() ? "" : ", ") + names.back();
  }
  app.add_option("--topic", topic, names_text)->check(CLI::IsMember(names));
  app.add_option("--count", opt.count, "Stop after N samples (default: until the timeout or Ctrl-C)");
  app.add_option("--timeout", opt.timeout_s, "Give up after S seconds (0: never; default 10)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--domain", opt.domain_id, "DDS domain id (default 0)")->check(CLI::Range(0, 232));
  keel::app::cli_conventions(app, "keel-listen");
  if (const int rc = keel::app::parse_cli(app, argc, argv, "keel-listen"); rc >= 0) return rc;
  opt.topic = *keel::net::dds::topic_by_name(topic);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cerr << "keel-listen: " << keel::net::dds::info(opt.topic).dds_name << " on domain "
            << opt.domain_id << " (" << keel::net::dds::config_source() << ")\n";
  const auto res = keel::net::dds::listen(
      opt, [](const std::string& line) { std::cout << line << std::endl; }, &g_stop);
  if (!res.error.empty()) {
    std::cerr << "keel-listen: " << res.error << '\n';
    return 4;
  }
  if (opt.count > 0 && res.received < opt.count) {
    std::cerr << "keel-listen: " << res.received << " of " << opt.count << " samples on "
              << keel::net::dds::info(opt.topic).dds_name << " within " << opt.timeout_s << " s\n";
    return 1;
  }
  return 0;
}
