// keel-trials: the standard manoeuvring trials of a vehicle file (app/trials.hpp):
// turning circle (20 deg and the rudder limit), zig-zag 10/10 and 20/20, vertical zig-zag
// 10/10 on the stern planes, pull-out, direct spiral. Prints the table; --json writes the
// figures as JSON (to stdout with --json -).
//   keel-trials --vehicle config/vehicles/ssn.toml [--rpm R] [--rudder D] [--json FILE]
// Exit codes: 0 done, 2 usage, 3 the vehicle file is refused, 4 a trial faulted.
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli.hpp"
#include "app/trials.hpp"
#include "config/vehicle_loader.hpp"

int main(int argc, char** argv) {
  CLI::App app{"keel-trials: standard manoeuvring trials of a vehicle file, as a table and JSON"};
  std::string vehicle = "config/vehicles/ssn.toml";
  std::string json;
  keel::app::TrialSettings st;
  app.add_option("--vehicle", vehicle, "Vehicle file (default config/vehicles/ssn.toml)");
  app.add_option("--rpm", st.rpm, "Approach rpm (default 75 % of MAX_RPM)")->check(CLI::PositiveNumber);
  app.add_option("--rudder", st.turn_rudder_deg, "Turning-circle and pull-out rudder, deg (default 20)")
      ->check(CLI::Range(1.0, 90.0));
  app.add_option("--depth", st.depth_m, "Trial depth, m (default 150)")->check(CLI::Range(1.0, 11000.0));
  app.add_option("--json", json, "Write the figures as JSON to this file ('-': stdout, then no table)");
  keel::app::cli_conventions(app, "keel-trials");
  if (const int rc = keel::app::parse_cli(app, argc, argv, "keel-trials"); rc >= 0) return rc;
  std::string why;
  auto text = keel::config::read_file(vehicle, why);
  if (!text) {
    std::cerr << vehicle << ": " << why << '\n';
    return 3;
  }
  keel::config::Diagnostics diag;
  auto vf = keel::config::load_vehicle(*text, vehicle, diag);
  for (const auto& w : diag.warnings()) std::cerr << w << '\n';
  if (!vf) {
    std::cerr << diag.text() << '\n';
    return 3;
  }
  const auto r = keel::app::run_trials(vf->params, vf->name + " (" + vehicle + ")", st);
  if (json == "-") {
    std::cout << keel::app::trials_json(r) << '\n';
  } else {
    std::cout << keel::app::trials_table(r);
    if (!json.empty()) {
      std::ofstream f(json);
      f << keel::app::trials_json(r) << '\n';
      if (!f) {
        std::cerr << json << ": cannot write\n";
        return 4;
      }
    }
  }
  return r.faults == 0 ? 0 : 4;
}
