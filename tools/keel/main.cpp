// keel: the command-line front end. Subcommands run, batch, replay, check-config.
// Exit codes: 0 ok, 2 usage, 3 bad configuration, 4 runtime fault (README.md).
// The last line on stdout of run, batch and replay is one JSON summary object.
#include <cmath>
#include <csignal>
#include <ctime>
#include <sys/stat.h>
#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "app/cli.hpp"
#include "app/run_config.hpp"
#include "app/scenario_check.hpp"
#include "app/summary.hpp"
#include "app/topology.hpp"
#include "net/dis/config.hpp"
#include "config/uuvmodel_import.hpp"
#include "hal/realtime.hpp"
#include "config/key_file.hpp"
#include "kernel/crew/auth.hpp"
#include "kernel/status.hpp"
#include "kernel/thread_name.hpp"

namespace {

using keel::ExitCode;
std::atomic<bool> g_stop{false};
// main()'s first instant (CLOCK_MONOTONIC, ns): start-up to the first tick is measured from it.
int64_t g_main_entry_ns = 0;
int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void on_signal(int) { g_stop.store(true); }

int code(ExitCode c) { return static_cast<int>(c); }

struct CommonRun {
  std::string config_path;
  double rate_hz = 0;
  double duration_s = 0;
  bool quiet = false;
  std::string log_path;
  bool no_realtime = false;
  std::string dis;  // --dis HOST:PORT
  bool crew_bench_mode = false;
  std::string crew_keys;
  int dds = -1;  // --dds 1, --no-dds 0, -1: as configured
  std::string vehicle_path;  // --vehicle FILE: [vehicle] file
  std::string scenario_path;  // batch --scenario FILE
  std::string csv_path;       // batch --out run.csv
  bool csv_forces = false;    // batch --forces: force and moment columns in --out
  std::string tracks_path;    // batch --tracks tracks.csv
  std::string sensors_path;   // batch --sensors-out sensors.json (trackers with their observations)
  std::string can_bus;     // --can SPEC
  std::string can_log;     // --can-log FILE
  std::string can_replay;  // --can-replay FILE
  bool demo = false;       // --demo: the built-in three-person crew
  std::string run_dir;     // --run-dir DIR: where --demo keeps its keys and input log
  std::string demo_gateway = "cannelloni:127.0.0.1:20001:20000";  // --demo-gateway SPEC|none
  int sea_state = -1;      // --sea-state N: [sea] state
  int64_t sea_seed = -1;   // --sea-seed N: [sea] seed
  double wind_from_deg = -1;  // --wind-from DEG: [sea] wind_from_deg
  bool check = false;      // batch --check: judge the scenario's [[expect]] entries
};

// A TOML basic string for `s`.
std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + '"';
}

// Loads the base configuration (embedded default or --config) and applies the
// command-line overrides; returns the effective text.
std::optional<std::string> effective_config(const CommonRun& o, keel::config::Diagnostics& diag,
                                            const std::string& extra_over = "") {
  std::string base = keel::app::kEmbeddedConfig;
  std::string name = "embedded default (config/keel.toml)";
  if (!o.config_path.empty()) {
    std::string why;
    auto text = keel::config::read_file(o.config_path, why);
    if (!text) {
      diag.error(o.config_path, 0, "", why);
      return std::nullopt;
    }
    base = *text;
    name = o.config_path;
  }
  std::string over;
  if (o.rate_hz > 0) over += "kernel.rate_hz = " + std::to_string(o.rate_hz) + "\n";
  if (!o.dis.empty()) over += "dis.enabled = true\ndis.address = \"" + o.dis + "\"\n";
  if (o.crew_bench_mode) over += "crew.bench_mode = true\n";
  if (!o.crew_keys.empty()) {
    std::string q;
    for (char c : o.crew_keys) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    over += "crew.keys = \"" + q + "\"\n";
  }
  if (o.dds >= 0) over += std::string("dds.enabled = ") + (o.dds ? "true" : "false") + "\n";
  if (!o.vehicle_path.empty()) over += "vehicle.file = " + toml_string(o.vehicle_path) + "\n";
  over += extra_over;
  if (o.sea_state >= 0) over += "sea.state = " + std::to_string(o.sea_state) + "\n";
  if (o.sea_seed >= 0) over += "sea.seed = " + std::to_string(o.sea_seed) + "\n";
  if (o.wind_from_deg >= 0) {
    char num[64];
    std::snprintf(num, sizeof num, "%.17g", o.wind_from_deg);
    std::string n(num);
    if (n.find_first_of(".en") == std::string::npos) n += ".0";
    over += "sea.wind_from_deg = " + n + "\n";
  }
  if (!o.can_bus.empty()) over += "can.bus = " + toml_string(o.can_bus) + "\n";
  if (!o.can_log.empty()) over += "can.log = " + toml_string(o.can_log) + "\n";
  if (!o.can_replay.empty()) over += "can.replay = " + toml_string(o.can_replay) + "\n";
  return keel::config::merge_toml(base, name, over, diag);
}

// Reads the effective run configuration (--config, or the embedded default, plus the
// command-line overrides). The merged text is re-serialized, so its line numbers are not
// the file's, and an override replaces a key before anyone reads the file's value (issue
// 15 item 15: `--no-dds` moved an error to the wrong line; `--rate 20` hid rate_hz =
// "fast"). So, with overrides, the file as written is read too, on its own: its errors are
// reported with its own lines, even for a key an option overrides (an override never
// makes a broken file right), except a file a path option replaces (--vehicle,
// --crew-keys, --can-log, --can-replay: that file is not used). Errors elsewhere (the
// command line, the files named) come from the merged reading.
keel::app::RunConfig read_effective_config(const CommonRun& o, keel::config::Diagnostics& diag,
                                           keel::config::FileBundle& files, const std::string& extra_over = "") {
  keel::app::RunConfig cfg;
  keel::config::Diagnostics merged_diag;
  auto text = effective_config(o, merged_diag, extra_over);
  const std::string name = o.config_path.empty() ? "embedded default" : o.config_path;
  if (text) cfg = keel::app::read_run_config(*text, name, files, merged_diag);
  std::optional<std::string> base;
  if (text && !o.config_path.empty()) base = keel::config::read_file(o.config_path);
  if (!base || *base == *text) {
    diag.append(merged_diag);
    return cfg;
  }
  keel::config::Diagnostics base_diag;
  keel::config::FileBundle scratch;
  (void)keel::app::read_run_config(*base, name, scratch, base_diag);
  std::vector<std::string> replaced;  // keys whose file a path option replaces
  if (!o.vehicle_path.empty()) replaced.emplace_back("vehicle.file");
  if (!o.crew_keys.empty()) replaced.emplace_back("crew.keys");
  if (!o.can_log.empty()) replaced.emplace_back("can.log");
  if (!o.can_replay.empty()) replaced.emplace_back("can.replay");
  const std::string prefix = name + ":";
  auto in_file = [&](const std::string& l) { return l.compare(0, prefix.size(), prefix) == 0; };
  std::vector<std::string> file_errors;
  for (const auto& l : base_diag.lines()) {
    if (!in_file(l)) continue;  // a file it names: the merged reading reports what is used
    bool skip = false;
    for (const auto& k : replaced) skip = skip || l.find(": " + k + ":") != std::string::npos;
    if (!skip) file_errors.push_back(l);
  }
  for (const auto& l : file_errors) diag.add_line(l);
  for (const auto& l : merged_diag.lines()) {
    // The merged text's lines are not the file's: its errors in the file are the file's own
    // reading's (above), unless that found none (an error only the combination makes).
    if (!in_file(l) || file_errors.empty()) diag.add_line(l);
  }
  return cfg;
}

// A one-line progress bar on stderr (batch runs on a terminal only).
void print_progress(keel::app::Topology& topo, uint64_t total_ticks, bool final) {
  keel::kernel::StatusSnapshot s;
  if (topo.kernel().status().read(s) == 0 && !final) return;
  const uint64_t done = final ? total_ticks : std::min(s.tick + 1, total_ticks);
  const double frac = total_ticks ? static_cast<double>(done) / static_cast<double>(total_ticks) : 1.0;
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(frac * kWidth);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(kWidth - filled), '-');
  std::fprintf(stderr, "\rkeel batch [%s] %3d%% t=%.0f s%s", bar.c_str(), static_cast<int>(frac * 100.0),
               static_cast<double>(done) / topo.kernel().rate_hz(), final ? "\n" : "");
  std::fflush(stderr);
}

int run_topology(keel::app::Topology& topo, const CommonRun& o, bool realtime,
                 uint64_t progress_total_ticks = 0, const keel::hal::RealtimeResult* locked = nullptr) {
  const bool progress = progress_total_ticks > 0 && !o.quiet && isatty(STDERR_FILENO) != 0;
  topo.freeze();
  std::atomic<bool> rt_done{!realtime};
  // Host services that delay wake-ups (DAMON sampling physical memory): read here, on the
  // main thread, not on the kernel thread before its first tick.
  std::vector<std::string> host_interference;
  if (realtime) host_interference = keel::hal::host_interference();
  // The main thread waits for the kernel thread's end (prompt shutdown) or its next poll.
  std::mutex end_mu;
  std::condition_variable end_cv;
  bool ended = false;
  std::thread kernel_thread([&] {
    keel::kernel::name_this_thread("keel-kernel");
    if (realtime) {
      topo.realtime = keel::hal::apply_realtime(topo.config().realtime, locked);
      topo.realtime->host_interference = std::move(host_interference);
      rt_done.store(true, std::memory_order_release);
    }
    topo.startup_ms = static_cast<double>(monotonic_ns() - g_main_entry_ns) / 1e6;
    topo.run(g_stop);
    {
      const std::lock_guard<std::mutex> lk(end_mu);
      ended = true;
    }
    end_cv.notify_all();
  });
  keel::app::StatusPrinter printer(topo.kernel(), o.quiet || progress, &topo.io_alarms());
  bool warned = false;
  // What the real-time set-up was refused, and the host services that delay wake-ups.
  const auto print_realtime_warnings = [&topo] {
    for (const std::string& w : {topo.realtime->warning(), topo.realtime->host_warning()}) {
      if (!w.empty()) std::cerr << "keel: " << w << '\n';
    }
  };
  size_t narrated = 0;  // demo script steps printed
  auto narrate = [&] {
    auto* demo = topo.demo_runner();
    if (!demo || o.quiet) return;
    const auto script = keel::panels_can::demo_script();
    for (const size_t done = demo->steps_done(); narrated < done; ++narrated) {
      const auto& st = script[narrated];
      if (*st.say) std::fprintf(stderr, "keel: demo t=%5.1fs %s\n", st.t_s, st.say);
    }
  };
  // Wake often enough to print once a second and to drain events promptly: 200 ms (5
  // wake-ups a second: an idle boat's CPU is measured against cyclictest's), 50 ms for the
  // demo's narration and the progress bar; at once when the kernel thread ends.
  const auto poll_period = std::chrono::milliseconds(o.demo || progress ? 50 : 200);
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(end_mu);
      end_cv.wait_for(lk, poll_period, [&] { return ended; });
    }
    if (realtime && !warned && rt_done.load(std::memory_order_acquire)) {
      print_realtime_warnings();
      warned = true;
    }
    narrate();
    printer.poll(false);
    if (progress) print_progress(topo, progress_total_ticks, false);
    if (printer.kernel_done()) break;
  }
  kernel_thread.join();
  if (realtime && !warned) {
    print_realtime_warnings();
  }
  printer.poll(true);
  if (progress) print_progress(topo, progress_total_ticks, true);
  return 0;
}

// `note`: printed on stderr just before the summary. `check`: batch --check's scenario and
// CSV (its table goes to stdout before the summary; a failure exits kCheckFailed).
// `sensors_path`: batch --sensors-out (trackers with their observations, JSON).
struct CheckJob {
  const keel::config::Scenario* scenario = nullptr;
  std::string csv_path;
  bool remove_csv = false;
};
int finish(keel::app::Topology& topo, ExitCode rc_ok, const std::string& note = "", const CheckJob& check = {},
           const std::string& sensors_path = "") {
  ExitCode rc = rc_ok;
  std::string log_error;
  if (auto* csv = topo.csv()) {
    std::string err;
    if (!csv->close(err)) {
      std::cerr << "keel: " << err << '\n';
      rc = ExitCode::kRuntimeFault;
    }
  }
  if (auto* tracks = topo.tracks()) {
    std::string err;
    if (!tracks->close(err)) {
      std::cerr << "keel: " << err << '\n';
      rc = ExitCode::kRuntimeFault;
    }
  }
  if (auto* log = topo.log()) {
    if (!log->close(topo.kernel().ticks(), topo.kernel().state_hash(), log_error)) {
      std::cerr << "keel: " << log_error << '\n';
      rc = ExitCode::kRuntimeFault;
    } else if (!log_error.empty()) {
      std::cerr << "keel: " << log_error << '\n';
    }
  }
  std::string summary = keel::app::summary_json(topo);
  if (check.scenario && rc == ExitCode::kOk) {
    const auto result = keel::app::check_scenario(*check.scenario, check.csv_path, summary);
    std::cout << keel::app::format_check_table(*check.scenario, result);
    auto j = nlohmann::ordered_json::parse(summary);
    j["check"] = {{"checks", result.rows.size()}, {"failed", result.failed}, {"error", result.error}};
    summary = j.dump();
    if (result.failed > 0 || !result.error.empty()) rc = ExitCode::kCheckFailed;
  }
  if (check.remove_csv) std::remove(check.csv_path.c_str());
  if (!note.empty()) std::cerr << note;
  if (!sensors_path.empty()) {
    std::ofstream f(sensors_path);
    f << keel::app::sensors_json(topo, true) << '\n';
    if (!f) {
      std::cerr << "keel: " << sensors_path << ": cannot write the sensors file\n";
      rc = ExitCode::kRuntimeFault;
    }
  }
  std::cout << summary << std::endl;
  return code(rc);
}

// Fresh random keys for `stations` (ID:NAME each). False and `error` when OpenSSL fails.
bool fresh_keys(const std::vector<std::pair<int, std::string>>& stations,
                std::vector<keel::kernel::crew::StationKey>& keys, std::string& error) {
  for (const auto& [id, name] : stations) {
    keel::kernel::crew::StationKey k;
    k.id = static_cast<keel::kernel::crew::StationId>(id);
    k.name = name;
    if (!keel::kernel::crew::random_key(k.key)) {
      error = "OpenSSL RAND_bytes failed";
      return false;
    }
    keys.push_back(k);
  }
  return true;
}

// mkdir -p with mode 0700 for what it creates. False and `error` naming the directory.
bool make_dirs(const std::string& path, std::string& error) {
  for (size_t i = 1; i <= path.size(); ++i) {
    if (i != path.size() && path[i] != '/') continue;
    const std::string d = path.substr(0, i);
    if (::mkdir(d.c_str(), 0700) != 0 && errno != EEXIST) {
      error = d + ": cannot create directory: " + std::strerror(errno);
      return false;
    }
  }
  return true;
}

// --demo: the run directory (created 0700), its key file (0600, fresh keys for the three
// demo stations and a fourth for a visitor's keel-console) and the configuration overlay.
// Returns "" and fills `demo`, `over` and `o.log_path`, or the error line.
std::string prepare_demo(CommonRun& o, keel::app::DemoSetup& demo, std::string& over) {
  if (!o.can_bus.empty()) return "--demo runs its crew on the in-process bus; leave out --can";
  if (o.run_dir.empty()) {
    const char* state = std::getenv("XDG_STATE_HOME");
    const char* home = std::getenv("HOME");
    std::string base = state && *state ? std::string(state) : std::string(home && *home ? home : "/tmp") + "/.local/state";
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
    o.run_dir = base + "/keel/runs/" + stamp + "-" + std::to_string(::getpid());
  }
  std::string err;
  if (!make_dirs(o.run_dir, err)) return err;
  const std::string keys_path = o.run_dir + "/crew-keys.toml";
  std::vector<keel::kernel::crew::StationKey> keys;
  if (!fresh_keys({{1, "demo-ood"}, {2, "demo-helm"}, {3, "demo-weapons"}, {4, "visitor"}}, keys, err) ||
      !keel::config::write_key_file(keys_path, keys, err)) {
    return keys_path + ": " + err;
  }
  demo.keys = keys;
  demo.gateway = o.demo_gateway == "none" ? std::string() : o.demo_gateway;
  o.crew_keys = keys_path;
  o.can_bus = "inproc:demo";
  if (o.log_path.empty()) o.log_path = o.run_dir + "/input.keellog";
  // 50 m, course 000, 8 kn (81 rpm on the generic SSN): the crew's orders show at once.
  over += "vehicle.initial.depth_m = 50.0\nvehicle.initial.heading_deg = 0.0\n"
          "vehicle.initial.speed_mps = 4.12\nvehicle.initial.rpm = 81.0\n";
  return {};
}

// The directory this executable is in (the other tools are its siblings).
std::string bin_dir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("build/bin") : p.parent_path().string();
}

void print_demo_banner(const CommonRun& o, keel::app::Topology& topo) {
  const std::string keys = o.run_dir + "/crew-keys.toml";
  const std::string bin = bin_dir();
  std::cerr << "keel: DEMO: a three-person crew on the console CAN bus (in-process), signed frames from\n"
               "keel:   keel-console's encoder: OOD station 1, Helmsman station 2, Weapons Officer station 3.\n"
               "keel:   The OOD orders 18 m (periscope depth), course 090, ahead standard; the Helmsman follows.\n";
  std::cerr << "keel: run directory " << o.run_dir << " (fresh keys, mode 0600: " << keys << ")\n";
  if (topo.dis()) {
    std::cerr << "keel: DIS Entity State PDUs to " << keel::net::dis::format_endpoint(topo.config().dis.destination)
              << " (marking " << topo.config().dis.marking << ")\n";
  }
  std::cerr << "keel: attach:\n";
  if (auto* r = topo.demo_runner(); r && r->gateway_open()) {
    // The gateway spec is peer:local as Keel sees it; the console sees it the other way round.
    std::string spec = o.demo_gateway;  // cannelloni:HOST:PEER:LOCAL
    const auto c3 = spec.rfind(':');
    const auto c2 = spec.rfind(':', c3 - 1);
    const std::string host_part = spec.substr(0, c2);
    const std::string peer = spec.substr(c2 + 1, c3 - c2 - 1), local = spec.substr(c3 + 1);
    std::cerr << "keel:   " << bin << "/keel-console --can " << host_part << ":" << local << ":" << peer
              << " --station 4 --role all --key-file " << keys << "\n";
  } else if (auto* rr = topo.demo_runner(); rr && !rr->gateway_note().empty()) {
    std::cerr << "keel:   (" << rr->gateway_note() << ")\n";
  }
  if (topo.dds()) {
    std::cerr << "keel:   " << bin << "/keel-listen --topic vehicle_state   (DDS, loopback)\n";
    if (std::filesystem::exists(bin + "/keel-render")) std::cerr << "keel:   " << bin << "/keel-render   (DDS)\n";
  }
  std::cerr << "keel: Ctrl-C ends the run: a JSON summary, and the input log that replays it.\n";
}

// keel sea: the [sea] of the effective configuration, and the height at given points (the
// hex-float bits too, so another process, keel-render, can be compared to the last bit).
int cmd_sea(const CommonRun& o, const std::vector<std::string>& at) {
  keel::config::Diagnostics diag;
  keel::config::FileBundle files;
  keel::app::RunConfig cfg = read_effective_config(o, diag, files);
  if (!diag.ok()) {
    std::cerr << diag.text() << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  const keel::dynamics::WaveField w(cfg.sea);
  const auto& row = keel::dynamics::sea_state_row(cfg.sea.state);
  std::printf("{\"state\":%d,\"hs_m\":%.17g,\"tp_s\":%.17g,\"seed\":%llu,\"wind_from_deg\":%.17g,\"gamma\":%.17g,"
              "\"components\":%zu,\"max_height_m\":%.17g,\"source\":\"%s\",\"heights\":[",
              cfg.sea.state, row.hs_m, row.tp_s, static_cast<unsigned long long>(cfg.sea.seed), cfg.sea.wind_from_deg,
              cfg.sea.gamma, w.size(), w.max_height_m(), row.source);
  for (size_t i = 0; i < at.size(); ++i) {
    double n = 0, e = 0, t = 0;
    char tail = 0;
    if (std::sscanf(at[i].c_str(), "%lf,%lf,%lf%c", &n, &e, &t, &tail) != 3 || !std::isfinite(n) ||
        !std::isfinite(e) || !std::isfinite(t)) {
      std::printf("]}\n");
      std::cerr << "keel sea: --at wants NORTH_M,EAST_M,T_S (three numbers)\n";
      return code(ExitCode::kUsage);
    }
    const double h = w.height_m(n, e, t);
    std::printf("%s{\"north_m\":%.17g,\"east_m\":%.17g,\"t_s\":%.17g,\"height_m\":%.17g,\"hex\":\"%a\"}",
                i ? "," : "", n, e, t, h, h);
  }
  std::printf("]}\n");
  return 0;
}

int cmd_run(const CommonRun& o_in, keel::app::Mode mode) {
  CommonRun o = o_in;
  keel::config::Diagnostics diag;
  keel::config::FileBundle files;
  // A batch scenario sets the rate, duration, vehicle and initial state unless the command
  // line does; they go into the effective configuration so an input log replays them.
  std::optional<keel::config::Scenario> scenario;
  std::string scenario_over;
  if (!o.scenario_path.empty()) {
    auto stext = files.get(o.scenario_path);
    if (!stext) {
      std::cerr << o.scenario_path << ": cannot read scenario: " << files.last_error() << '\n';
      return code(ExitCode::kBadConfiguration);
    }
    scenario = keel::config::load_scenario(*stext, o.scenario_path, diag);
    if (!scenario) {
      std::cerr << diag.text() << '\n';
      return code(ExitCode::kBadConfiguration);
    }
    if (o.rate_hz <= 0) o.rate_hz = scenario->rate_hz;
    if (o.duration_s <= 0) o.duration_s = scenario->duration_s;
    if (o.vehicle_path.empty()) o.vehicle_path = scenario->vehicle;
    for (const auto& [k, v] : scenario->initial) {
      char num[64];
      std::snprintf(num, sizeof num, "%.17g", v);
      std::string n(num);
      if (n.find_first_of(".en") == std::string::npos) n += ".0";
      scenario_over += "vehicle.initial." + k + " = " + n + "\n";
    }
    for (const auto& [k, v] : scenario->sea) {
      char num[64];
      if (k == "state" || k == "seed") {
        std::snprintf(num, sizeof num, "%lld", static_cast<long long>(v));
      } else {
        std::snprintf(num, sizeof num, "%.17g", v);
      }
      std::string n(num);
      if (k != "state" && k != "seed" && n.find_first_of(".en") == std::string::npos) n += ".0";
      scenario_over += "sea." + k + " = " + n + "\n";
    }
  }
  keel::app::DemoSetup demo;
  if (o.demo) {
    if (scenario) {
      std::cerr << "keel: --demo and --scenario: choose one\n";
      return code(ExitCode::kUsage);
    }
    if (const std::string e = prepare_demo(o, demo, scenario_over); !e.empty()) {
      std::cerr << "keel: " << e << '\n';
      return code(e.rfind("--", 0) == 0 ? ExitCode::kUsage : ExitCode::kRuntimeFault);
    }
    if (mode == keel::app::Mode::kBatch && o.duration_s <= 0) {
      o.duration_s = keel::panels_can::demo_script().back().t_s;
    }
    // The demo's world: the contacts of config/demo.toml (compiled in), nothing else of it.
    scenario = keel::config::load_scenario(keel::app::kEmbeddedDemo, "config/demo.toml (embedded)", diag);
    if (!scenario) {
      std::cerr << diag.text() << '\n';
      return code(ExitCode::kBadConfiguration);
    }
    scenario->orders.clear();
    scenario->checks = {};
  }
  if (o.csv_forces && o.csv_path.empty()) {
    std::cerr << "keel batch: --forces needs --out FILE (the CSV that gets the force columns)\n";
    return code(ExitCode::kUsage);
  }
  CheckJob check;
  if (o.check) {
    if (!scenario) {
      std::cerr << "keel batch: --check needs --scenario FILE (its [[expect]] entries)\n";
      return code(ExitCode::kUsage);
    }
    if (scenario->checks.empty()) {
      std::cerr << scenario->file << ": no [[expect]] or [[reference]] entries to check\n";
      return code(ExitCode::kBadConfiguration);
    }
    const auto cols = keel::app::csv_columns();
    for (const auto& e : scenario->checks.expects) {
      if (!e.field.empty() && std::find(cols.begin(), cols.end(), e.field) == cols.end()) {
        std::string allowed;
        for (const auto& c : cols) allowed += (allowed.empty() ? "" : ", ") + c;
        diag.error(scenario->file, e.line, "expect.field", "'" + e.field + "' is not a CSV column (allowed: " + allowed + ")");
      }
    }
    if (!diag.ok()) {
      std::cerr << diag.text() << '\n';
      return code(ExitCode::kBadConfiguration);
    }
    check.scenario = &*scenario;
    if (o.csv_path.empty()) {
      char tmpl[] = "/tmp/keel-check-XXXXXX.csv";
      const int fd = ::mkstemps(tmpl, 4);
      if (fd < 0) {
        std::cerr << "keel batch --check: cannot create a temporary CSV in /tmp: " << std::strerror(errno) << '\n';
        return code(ExitCode::kRuntimeFault);
      }
      ::close(fd);
      o.csv_path = tmpl;
      check.remove_csv = true;
    }
    check.csv_path = o.csv_path;
  }
  keel::app::RunConfig cfg = read_effective_config(o, diag, files, scenario_over);
  if (!diag.ok()) {
    std::cerr << diag.text() << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  keel::app::RunOptions opt;
  opt.mode = mode;
  opt.log_path = o.log_path;
  opt.scenario = scenario ? &*scenario : nullptr;
  opt.demo = o.demo ? &demo : nullptr;
  opt.csv_path = o.csv_path;
  opt.csv_forces = o.csv_forces;
  opt.tracks_path = o.tracks_path;
  opt.csv_interval_s = scenario ? scenario->output_interval_s : 0.0;
  if (o.duration_s > 0) {
    // Simulated seconds (README): a live run frozen by DIS Stop/Freeze runs on until its
    // simulated time reaches the duration; batch has no freeze, its tick count is the same.
    const uint64_t ticks = static_cast<uint64_t>(std::llround(o.duration_s * cfg.kernel.rate_hz));
    if (mode == keel::app::Mode::kBatch) {
      opt.max_ticks = ticks;
    } else {
      opt.max_sim_time_ns = static_cast<int64_t>(ticks) * static_cast<int64_t>(std::llround(1e9 / cfg.kernel.rate_hz));
    }
  }
  // A live run locks its memory before the configure phase allocates (start-up: the tables
  // are then populated as they are mapped, not faulted in page by page).
  const bool realtime = mode == keel::app::Mode::kLive && !o.no_realtime;
  std::optional<keel::hal::RealtimeResult> locked;
  if (realtime) locked = keel::hal::lock_memory_early(cfg.realtime);
  auto topo = keel::app::Topology::build(cfg, opt, files, diag);
  if (!topo) {
    std::cerr << diag.text() << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  if (auto* bus = topo->can_bus()) {
    std::cerr << "keel: can on " << topo->config().can.bus << " (" << bus->port().name()
              << (bus->port().fd_capable() ? ", CAN FD" : ", classic") << ")\n";
  }
  if (auto* dds = topo->dds()) {
    std::cerr << "keel: dds on domain " << dds->config().domain_id << " ("
              << keel::net::dds::config_source() << ")\n";
  }
  if (o.demo && mode == keel::app::Mode::kLive) print_demo_banner(o, *topo);
  if (mode == keel::app::Mode::kLive && !o.demo && !scenario && o.config_path.empty() && o.can_bus.empty() &&
      o.can_replay.empty() && !o.quiet) {
    std::cerr << "keel: the embedded default with nothing driving the boat; for the crew demo run "
                 "`keel run --demo` (make run), for a scenario `keel run --scenario FILE`\n";
  }
  if (scenario && mode == keel::app::Mode::kLive && !o.quiet) {
    std::cerr << "keel: scenario " << scenario->file
              << (scenario->description.empty() ? std::string() : ": " + scenario->description) << " ("
              << scenario->orders.size() << " orders, " << scenario->crew.claims.size() << " claims, "
              << scenario->crew.faults.size() << " faults, " << o.duration_s << " s on the real clock)\n";
  }
  run_topology(*topo, o, realtime, mode == keel::app::Mode::kBatch ? opt.max_ticks : 0, locked ? &*locked : nullptr);
  std::string note;
  if (o.demo && mode == keel::app::Mode::kLive && !o.log_path.empty()) {
    note = "keel: input log " + o.log_path + "\nkeel: replay it with: keel replay " + o.log_path +
           "   (gives the same state_hash)\n";
  }
  return finish(*topo, ExitCode::kOk, note, check, o.sensors_path);
}

int cmd_replay(const std::string& path, bool quiet) {
  std::string err;
  auto log = keel::kernel::read_input_log(path, err);
  if (!log) {
    std::cerr << "keel replay: " << err << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  keel::config::FileBundle files;
  auto text = files.parse(log->config_text, err);
  if (!text) {
    std::cerr << "keel replay: " << path << ": " << err << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  if (!log->complete) {
    std::cerr << "keel replay: " << log->end_note << "; replaying the " << log->ticks
              << " complete ticks (the summary says replay_partial)\n";
  }
  if (log->dropped_records > 0) {
    std::cerr << "keel replay: " << path << ": " << log->dropped_records
              << " records were dropped while recording; the replay may diverge\n";
  }
  keel::config::Diagnostics diag;
  auto cfg = keel::app::read_run_config(*text, path + " (recorded configuration)", files, diag);
  if (!diag.ok()) {
    std::cerr << diag.text() << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  keel::app::RunOptions opt;
  opt.mode = keel::app::Mode::kReplay;
  opt.max_ticks = log->ticks;
  opt.replay = &*log;
  auto topo = keel::app::Topology::build(cfg, opt, files, diag);
  if (!topo) {
    std::cerr << diag.text() << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  CommonRun o;
  o.quiet = quiet;
  run_topology(*topo, o, false);
  ExitCode rc = ExitCode::kOk;
  auto* v = topo->verifier();
  if (v->diverged()) {
    std::cerr << "keel replay: diverged from the recording at tick " << v->first_divergent_tick()
              << '\n';
    rc = ExitCode::kRuntimeFault;
  } else if (log->complete && topo->kernel().state_hash() != log->final_hash) {
    std::cerr << "keel replay: final state_hash differs from the recording\n";
    rc = ExitCode::kRuntimeFault;
  }
  return finish(*topo, rc);
}

int cmd_check_config(const std::vector<std::string>& paths) {
  int rc = code(ExitCode::kOk);
  for (const auto& p : paths) {
    keel::config::Diagnostics diag;
    keel::config::FileBundle files;
    std::string why;
    auto text = keel::config::read_file(p, why);
    if (!text) {
      std::cerr << p << ": " << why << '\n';
      rc = code(ExitCode::kBadConfiguration);
      continue;
    }
    (void)keel::app::check_file(p, *text, files, diag);
    for (const auto& w : diag.warnings()) std::cerr << w << '\n';
    if (!diag.ok()) {
      std::cerr << diag.text() << '\n';
      rc = code(ExitCode::kBadConfiguration);
    } else {
      std::cout << p << ": ok\n";
    }
  }
  return rc;
}

// keel import-uuvmodel FILE.H: a legacy UUVmodel.H coefficient file -> Keel vehicle file.
int cmd_import_uuvmodel(const std::string& path, const std::string& out_path, const std::string& name,
                        const std::string& label, const std::string& branch_name) {
  std::string why;
  auto text = keel::config::read_file(path, why);
  if (!text) {
    std::cerr << path << ": " << why << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  const auto branch = branch_name == "si" ? keel::config::UuvBranch::kSi : keel::config::UuvBranch::kBritish;
  keel::config::Diagnostics diag;
  auto model = keel::config::parse_uuvmodel(*text, path, branch, diag);
  std::string toml;
  if (diag.ok()) {
    toml = keel::config::uuvmodel_to_vehicle_toml(model, name.empty() ? path : name,
                                                  label.empty() ? path : label, branch, diag);
  }
  if (!diag.ok()) {
    std::cerr << diag.text() << '\n';
    return code(ExitCode::kBadConfiguration);
  }
  if (out_path.empty() || out_path == "-") {
    std::cout << toml;
    return code(ExitCode::kOk);
  }
  std::FILE* f = std::fopen(out_path.c_str(), "wb");
  if (!f || std::fwrite(toml.data(), 1, toml.size(), f) != toml.size() || std::fclose(f) != 0) {
    std::cerr << out_path << ": cannot write file\n";
    return code(ExitCode::kRuntimeFault);
  }
  return code(ExitCode::kOk);
}

// keel keygen PATH --station ID[:NAME]...: a crew key file with fresh random keys.
int cmd_keygen(const std::string& path, const std::vector<std::string>& stations, bool force) {
  namespace crew = keel::kernel::crew;
  std::vector<crew::StationKey> keys;
  for (const auto& s : stations) {
    crew::StationKey k;
    const auto colon = s.find(':');
    const std::string id = s.substr(0, colon);
    char* end = nullptr;
    const long v = std::strtol(id.c_str(), &end, 10);
    if (id.empty() || *end != '\0' || v < 1 || v > 253) {
      std::cerr << "keel keygen: --station " << s << ": id must be 1..253 (ID or ID:NAME)\n";
      return code(ExitCode::kUsage);
    }
    k.id = static_cast<crew::StationId>(v);
    k.name = colon == std::string::npos ? "station " + id : s.substr(colon + 1);
    if (!crew::random_key(k.key)) {
      std::cerr << "keel keygen: OpenSSL RAND_bytes failed\n";
      return code(ExitCode::kRuntimeFault);
    }
    keys.push_back(k);
  }
  if (!force && keel::config::read_file(path)) {
    std::cerr << "keel keygen: " << path << " exists (use --force to replace it)\n";
    return code(ExitCode::kUsage);
  }
  std::string err;
  if (!keel::config::write_key_file(path, keys, err)) {
    std::cerr << "keel keygen: " << err << '\n';
    return code(ExitCode::kRuntimeFault);
  }
  std::cout << path << ": " << keys.size() << " station keys (mode 0600)\n";
  return code(ExitCode::kOk);
}

}  // namespace

int main(int argc, char** argv) {
  g_main_entry_ns = monotonic_ns();
  {
    std::string err;  // before any thread: sized stacks instead of 8 MB each (all locked)
    if (!keel::hal::set_default_thread_stack(keel::hal::kThreadStackBytes, err)) {
      std::cerr << "keel: warning: " << err << '\n';
    }
  }
  CLI::App app{"Keel: a deterministic real-time submarine simulation kernel"};
  app.require_subcommand(1);

  CommonRun run_opts;
  auto add_common = [](CLI::App* sub, CommonRun& o) {
    sub->add_option("--config", o.config_path, "Run configuration (TOML); default: embedded config/keel.toml")
        ->check(CLI::ExistingFile);
    sub->add_option("--rate", o.rate_hz, "Tick rate in Hz (10..1000)")->check(CLI::Range(10.0, 1000.0));
    sub->add_option("--duration", o.duration_s,
                    "Stop after this many simulated seconds (time frozen by DIS Stop/Freeze does not count)")
        ->check(CLI::PositiveNumber);
    sub->add_flag("--quiet", o.quiet, "No status line on stderr");
    sub->add_option("--log", o.log_path, "Record every input and tick hash to this input log");
    sub->add_flag("--crew-bench-mode", o.crew_bench_mode,
                  "Crew inputs are NOT authenticated (bench wiring only; shown in the master state)");
    sub->add_option("--crew-keys,--key-file", o.crew_keys, "Crew key file (overrides crew.toml's keys)");
    sub->add_option("--sea-state", o.sea_state, "WMO sea state 0..9 (overrides [sea] state)")->check(CLI::Range(0, 9));
    sub->add_option("--sea-seed", o.sea_seed, "Wave realisation seed (overrides [sea] seed)")->check(CLI::NonNegativeNumber);
    sub->add_option("--wind-from", o.wind_from_deg, "Wind and waves from, degrees true (overrides [sea] wind_from_deg)")
        ->check(CLI::Range(0.0, 360.0));
    sub->add_option("--vehicle", o.vehicle_path, "Vehicle file (overrides [vehicle] file; default config/vehicles/ssn.toml)");
    sub->add_option("--can-replay", o.can_replay, "Play this candump log in as console CAN frames ([can] replay)")
        ->check(CLI::ExistingFile);
    sub->add_flag("--demo", o.demo,
                  "The built-in demo: a scripted three-person crew (OOD, Helmsman, Weapons Officer) sending "
                  "signed console CAN frames on the in-process bus (make run)");
    sub->add_option("--run-dir", o.run_dir,
                    "--demo: directory for the run's fresh key file and input log "
                    "(default $XDG_STATE_HOME/keel/runs/STAMP-PID, or ~/.local/state/...)");
  };
  auto* run = app.add_subcommand("run", "Run Keel in real time on its configuration");
  add_common(run, run_opts);
  run->add_flag("--no-realtime", run_opts.no_realtime, "Skip mlockall/SCHED_FIFO/affinity");
  run->add_option("--dis", run_opts.dis, "Join a DIS exercise: send to HOST:PORT (numeric IPv4), sets [dis] address")
      ->check([](const std::string& v) {
        return v.find_first_not_of("0123456789.:") == std::string::npos && v.find(':') != std::string::npos
                   ? std::string()
                   : std::string("--dis wants HOST:PORT with a numeric IPv4 host, e.g. 127.0.0.1:3000");
      });
  run->add_flag_callback("--dds", [&] { run_opts.dds = 1; }, "Publish and subscribe over DDS ([dds] enabled = true)");
  run->add_flag_callback("--no-dds", [&] { run_opts.dds = 0; }, "No DDS ([dds] enabled = false)");
  run->add_option("--can", run_opts.can_bus,
                  "Console CAN bus: socketcan:IFACE | cannelloni:HOST:PORT[:LOCALPORT] | inproc ([can] bus)");
  run->add_option("--can-log", run_opts.can_log, "Write every CAN frame in and out to this candump log ([can] log)");
  run->add_option("--demo-gateway", run_opts.demo_gateway,
                  "--demo: cannelloni tunnel a keel-console can join through (cannelloni:HOST:PEERPORT:LOCALPORT, "
                  "or none)");
  run->add_option("--scenario", run_opts.scenario_path,
                  "Scenario (the files keel batch runs) played live on the real clock: its vehicle, initial "
                  "state, claims, orders and faults at their times; stops at its duration_s unless --duration")
      ->check(CLI::ExistingFile);

  CommonRun batch_opts;
  auto* batch = app.add_subcommand("batch", "Run on the simulated clock, as fast as possible");
  add_common(batch, batch_opts);
  batch->add_option("--scenario", batch_opts.scenario_path,
                    "Scenario (TOML: vehicle, duration_s, rate_hz, [initial], [[orders]])")
      ->check(CLI::ExistingFile);
  batch->add_flag("--check", batch_opts.check,
                  "Judge the scenario's [[expect]]/[[reference]] entries: print expected, got and difference; "
                  "exit 5 when one fails");
  batch->add_option("--out", batch_opts.csv_path, "Write own-ship state as CSV here (a header row, then one row per output interval)");
  batch->add_flag("--forces", batch_opts.csv_forces,
                  "With --out: add the six forces and moments and their parts (hull, rigid_body, cross_flow, "
                  "control, propulsion, restoring, surface) as 48 more columns (README: batch CSV)");
  batch->add_option("--tracks", batch_opts.tracks_path,
                    "Write weapon and contact tracks as CSV here (t_s,id,kind,marking,north_m,east_m,depth_m,heading_deg,speed_mps,destroyed; one row per entity per output interval)");
  batch->add_option("--sensors-out", batch_opts.sensors_path,
                    "Write the sensors' trackers with every kept observation and the solution here (JSON; tools/tma-plot reads it)");

  std::string replay_path;
  bool replay_quiet = false;
  auto* replay = app.add_subcommand("replay", "Re-run an input log on the simulated clock and check its state hash");
  replay->add_option("LOG", replay_path, "Input log written by --log")->required()->check(CLI::ExistingFile);
  replay->add_flag("--quiet", replay_quiet, "No status line on stderr");

  std::vector<std::string> check_paths;
  auto* check = app.add_subcommand("check-config", "Validate configuration, vehicle or scenario files");
  check->add_option("FILE", check_paths, "Files to check")->required()->check(CLI::ExistingFile);

  std::string import_path, import_out, import_name, import_label, import_branch = "british";
  auto* import = app.add_subcommand("import-uuvmodel", "Convert a legacy UUVmodel.H coefficient file into a Keel vehicle file");
  import->add_option("FILE", import_path, "UUVmodel.H text (e.g. an appendix of the thesis)")->required()->check(CLI::ExistingFile);
  import->add_option("--out", import_out, "Write the vehicle file here (default: stdout)");
  import->add_option("--name", import_name, "Vehicle name for [vehicle] name");
  import->add_option("--label", import_label, "Origin quoted in every source (default: the file name)");
  import->add_option("--branch", import_branch, "Which branch of the inverted '#ifndef SI' guard: british (the #else branch) or si")
      ->check(CLI::IsMember({"british", "si"}));
  CommonRun sea_opts;
  std::vector<std::string> sea_at;
  auto* sea = app.add_subcommand("sea", "The sea surface of a run configuration: sea state row and wave heights");
  sea->add_option("--config", sea_opts.config_path, "Run configuration ([sea]; default: the embedded one)")
      ->check(CLI::ExistingFile);
  sea->add_option("--sea-state", sea_opts.sea_state, "WMO sea state 0..9 (overrides [sea] state)")->check(CLI::Range(0, 9));
  sea->add_option("--sea-seed", sea_opts.sea_seed, "Wave realisation seed (overrides [sea] seed)")->check(CLI::NonNegativeNumber);
  sea->add_option("--wind-from", sea_opts.wind_from_deg, "Wind and waves from, degrees true")->check(CLI::Range(0.0, 360.0));
  sea->add_option("--at", sea_at, "NORTH_M,EAST_M,T_S: print the surface height there (repeat)");

  std::string keygen_path;
  std::vector<std::string> keygen_stations;
  bool keygen_force = false;
  auto* keygen = app.add_subcommand("keygen", "Write a crew key file (one AES-128 key per station, mode 0600)");
  keygen->add_option("PATH", keygen_path, "Key file to write")->required();
  keygen->add_option("--station", keygen_stations, "Station as ID or ID:NAME (repeat)")->required();
  keygen->add_flag("--force", keygen_force, "Replace an existing file");

  keel::app::cli_conventions(app, "keel");
  if (const int rc = keel::app::parse_cli(app, argc, argv, "keel"); rc >= 0) return rc;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (*run) return cmd_run(run_opts, keel::app::Mode::kLive);
  if (*batch) {
    if (batch_opts.duration_s <= 0 && batch_opts.scenario_path.empty() && !batch_opts.demo) {
      std::cerr << "keel batch: give --scenario FILE, --demo or --duration SECONDS\n";
      return code(ExitCode::kUsage);
    }
    return cmd_run(batch_opts, keel::app::Mode::kBatch);
  }
  if (*replay) return cmd_replay(replay_path, replay_quiet);
  if (*check) return cmd_check_config(check_paths);
  if (*import) return cmd_import_uuvmodel(import_path, import_out, import_name, import_label, import_branch);
  if (*sea) return cmd_sea(sea_opts, sea_at);
  if (*keygen) return cmd_keygen(keygen_path, keygen_stations, keygen_force);
  return code(ExitCode::kUsage);
}
