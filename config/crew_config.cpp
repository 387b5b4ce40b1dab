#include "config/crew_config.hpp"

#include "config/key_file.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <sstream>

namespace keel::config {

using kernel::crew::CrewConfig;
using kernel::crew::AutohelmGains;
using kernel::crew::kRoles;
using kernel::crew::role_by_name;
using kernel::crew::RoleSet;
namespace {

std::string expand_home(const std::string& p) {
  if (p.empty() || p[0] != '~') return p;
  const char* home = std::getenv("HOME");
  return std::string(home ? home : "") + p.substr(1);
}

bool exists(const std::string& p) {
  struct stat st{};
  return ::stat(p.c_str(), &st) == 0;
}

}  // namespace

void read_crew_table(Table& t, CrewConfig& c) {
  c.keys_path = t.string("keys", c.keys_path);
  c.bench_mode = t.boolean("bench_mode", c.bench_mode);
  if (t.has("scenario_roles")) {
    RoleSet rs;
    for (const auto& name : t.strings("scenario_roles")) {
      if (auto r = role_by_name(name)) {
        rs.add(*r);
      } else {
        std::string allowed;
        for (const auto& ri : kRoles) allowed += (allowed.empty() ? "" : ", ") + std::string(ri.name);
        t.error("scenario_roles", "unknown role '" + name + "'; allowed: " + allowed);
      }
    }
    c.scenario_roles = rs;
  }
  c.heartbeat_timeout_s = t.number("heartbeat_timeout_s", 0.05, 60.0, c.heartbeat_timeout_s);
  c.relief_timeout_s = t.number("relief_timeout_s", 0.0, 3600.0, c.relief_timeout_s);
  c.alarm_hold_s = t.number("alarm_hold_s", 0.0, 3600.0, c.alarm_hold_s);
  c.scenario_heartbeat_period_s =
      t.number("scenario_heartbeat_period_s", 0.01, 60.0, c.scenario_heartbeat_period_s);
  if (c.scenario_heartbeat_period_s >= c.heartbeat_timeout_s) {
    t.error("scenario_heartbeat_period_s", "must be shorter than heartbeat_timeout_s");
  }
  if (t.has("eot_speeds_kn")) {
    auto v = t.numbers("eot_speeds_kn", 9, 9, -60.0, 60.0);
    if (v.size() == 9) std::copy(v.begin(), v.end(), c.eot_speeds_kn.begin());
  }
  if (auto a = t.table("autohelm", false)) {
    AutohelmGains& g = c.autohelm;
    g.lambda_psi_per_s = a->number("lambda_psi_per_s", 0.0, 10.0, g.lambda_psi_per_s);
    g.eta_psi_deg = a->number("eta_psi_deg", 0.0, 45.0, g.eta_psi_deg);
    g.phi_psi_rps = a->number("phi_psi_rps", 1e-4, 10.0, g.phi_psi_rps);
    g.yaw_sign = a->number("yaw_sign", -1.0, 1.0, g.yaw_sign);
    g.rudder_max_deg = a->number("rudder_max_deg", 0.0, 45.0, g.rudder_max_deg);
    g.k_z_rad_per_m = a->number("k_z_rad_per_m", 0.0, 10.0, g.k_z_rad_per_m);
    g.k_zi_rad_per_m_s = a->number("k_zi_rad_per_m_s", 0.0, 10.0, g.k_zi_rad_per_m_s);
    g.k_w_rad_per_mps = a->number("k_w_rad_per_mps", 0.0, 100.0, g.k_w_rad_per_mps);
    g.theta_max_rad = a->number("theta_max_rad", 0.0, 1.2, g.theta_max_rad);
    g.lambda_theta_per_s = a->number("lambda_theta_per_s", 0.0, 10.0, g.lambda_theta_per_s);
    g.eta_theta_deg = a->number("eta_theta_deg", 0.0, 45.0, g.eta_theta_deg);
    g.phi_theta_rps = a->number("phi_theta_rps", 1e-4, 10.0, g.phi_theta_rps);
    g.pitch_sign = a->number("pitch_sign", -1.0, 1.0, g.pitch_sign);
    g.planes_max_deg = a->number("planes_max_deg", 0.0, 45.0, g.planes_max_deg);
    g.fairwater_share = a->number("fairwater_share", -1.0, 1.0, g.fairwater_share);
    g.depth_integral_limit_m_s = a->number("depth_integral_limit_m_s", 0.0, 1e6, g.depth_integral_limit_m_s);
    g.rpm_per_mps = a->number("rpm_per_mps", 0.0, 1e4, g.rpm_per_mps);
    g.k_u_rpm_per_mps = a->number("k_u_rpm_per_mps", 0.0, 1e4, g.k_u_rpm_per_mps);
    g.k_ui_rpm_per_m = a->number("k_ui_rpm_per_m", 0.0, 1e4, g.k_ui_rpm_per_m);
    g.rpm_max = a->number("rpm_max", 0.0, 1e5, g.rpm_max);
    g.speed_integral_limit_m = a->number("speed_integral_limit_m", 0.0, 1e6, g.speed_integral_limit_m);
    g.u_ref_mps = a->number("u_ref_mps", 0.1, 50.0, g.u_ref_mps);
    g.u_min_mps = a->number("u_min_mps", 0.1, 50.0, g.u_min_mps);
    for (double s : {g.yaw_sign, g.pitch_sign}) {
      if (s != 1.0 && s != -1.0) a->error(s == g.yaw_sign ? "yaw_sign" : "pitch_sign", "allowed: 1 or -1");
    }
    a->finish();
  }
  t.finish();
}

bool looks_like_crew_config(const std::string& text) {
  // A plain line scan (std::regex trips GCC 12's -Wmaybe-uninitialized under SAN=1): an
  // [autohelm] table, or a crew key at the top level (before any table header; a run
  // configuration has none there). Issue 15 item 15: a crew file without
  // heartbeat_timeout_s was checked as a run configuration.
  static constexpr std::string_view kCrewKeys[] = {"keys", "bench_mode", "scenario_roles", "heartbeat_timeout_s",
                                                   "relief_timeout_s", "alarm_hold_s",
                                                   "scenario_heartbeat_period_s", "eot_speeds_kn"};
  std::istringstream in(text);
  std::string line;
  bool top = true;
  while (std::getline(in, line)) {
    const size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    const std::string_view l = std::string_view(line).substr(b);
    if (l.starts_with("[autohelm]")) return true;
    if (l.starts_with("[")) top = false;
    if (!top) continue;
    for (const std::string_view k : kCrewKeys) {
      if (!l.starts_with(k)) continue;
      const size_t e = l.find_first_not_of(" \t", k.size());
      if (e != std::string_view::npos && l[e] == '=') return true;
    }
  }
  return false;
}

bool looks_like_key_file(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    const std::string_view l = std::string_view(line).substr(b);
    if (l.starts_with("[[station]]")) return true;
    if (l.starts_with("format") && l.find("keel-crew-keys") != std::string_view::npos) return true;
  }
  return false;
}

void check_crew_config(const std::string& text, const std::string& file, Diagnostics& diag) {
  auto doc = Document::parse_text(text, file, diag);
  if (!doc) return;
  Table root = doc->root();
  CrewConfig c;
  read_crew_table(root, c);
  const std::string keys = expand_home(c.keys_path);
  if (diag.ok() && !keys.empty() && exists(keys)) {
    std::string err;
    if (!read_key_file(keys, c.keys, err)) diag.error(keys, 0, "", err);
  }
}

CrewConfig read_crew_config(Table* overrides, FileBundle& files, Diagnostics& diag) {
  CrewConfig c;
  std::string text = kEmbeddedCrewConfig;
  std::string name = "embedded default (config/crew.toml)";
  c.source = "embedded";
  if (overrides && overrides->has("file")) {
    const std::string path = overrides->string("file");
    auto t = files.get(path);
    if (!t) {
      overrides->error("file", "cannot read crew configuration '" + path + "': " + files.last_error());
      return c;
    }
    text = *t;
    name = path;
    c.source = path;
  }
  auto doc = Document::parse_text(text, name, diag);
  if (!doc) return c;
  Table root = doc->root();
  read_crew_table(root, c);
  if (overrides) {
    c.keys_path = overrides->string("keys", c.keys_path);
    c.bench_mode = overrides->boolean("bench_mode", c.bench_mode);
    overrides->finish();
  }
  if (!diag.ok()) return c;

  c.keys_path = expand_home(c.keys_path);
  if (c.keys_path.empty() || !exists(c.keys_path)) {
    c.keys_loaded = false;
    c.warnings.push_back("crew: no key file" + (c.keys_path.empty() ? std::string() : " at " + c.keys_path) +
                         ": consoles and panels will be refused (crew.unknown_station); "
                         "create one with `keel keygen`");
  } else {
    std::string err;
    if (!read_key_file(c.keys_path, c.keys, err)) {
      diag.error(c.keys_path, 0, "", err);
      return c;
    }
    c.keys_loaded = true;
  }
  if (c.bench_mode) {
    c.warnings.push_back("crew: BENCH MODE: crew inputs are not authenticated");
  }
  return c;
}

}  // namespace keel::config
