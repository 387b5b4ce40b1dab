// keel-panel: a minimal network panel. Publishes crew wire v1 messages, signed with the
// station's AES-128-CMAC key (crew::Signer / crew::encode_wire), as ControlInput samples
// on rt/keel/control_input, in this order: role claims, one control input, heartbeats.
//   keel-panel --key-file KEYS --station 2 --claim helmsman --role helmsman
//              --set rudder_deg=10 [--set rpm=120] [--heartbeat-for 5]
// Testing refusals: --tamper flips a bit of each MAC (crew.bad_mac); --key HEX signs
// with another key; --counter N sets the first freshness counter (default: the wall
// clock in microseconds, so successive runs keep increasing). SIGINT or SIGTERM ends the
// heartbeats early: the panel then waits for its acknowledgements and exits as usual (a
// test keeps one panel alive for as long as it needs, then stops it).
// Flooding (issue 15 item 6, hostile testing): --flood RATE --flood-for S publishes the
// control input (--set) again and again, each with a fresh counter, RATE samples a second
// (0: as fast as the writer goes) for S seconds, instead of the claims and heartbeats; sign
// it with --key (another key) or --tamper so every sample is forged. Prints one JSON line
// {"flood_written": N, "seconds": T, "write_errors": E} and exits 0 (no acknowledgements).
// Exit codes: 0 sent and acknowledged, 1 no Keel matched or not acknowledged, 2 usage,
// 3 bad key file, 4 DDS failure.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/cli.hpp"

#include "kernel/control_fields.hpp"
#include "config/key_file.hpp"
#include "kernel/crew/auth.hpp"
#include "kernel/crew/roles.hpp"
#include "kernel/crew/wire.hpp"
#include "net/dds/panel.hpp"

namespace crew = keel::kernel::crew;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }

bool parse_set(const std::string& s, crew::FieldValue& out, std::string& err) {
  const auto eq = s.find('=');
  if (eq == std::string::npos) {
    err = "--set " + s + ": expected FIELD=VALUE";
    return false;
  }
  const std::string name = s.substr(0, eq), value = s.substr(eq + 1);
  const auto f = keel::kernel::field_by_name(name);
  if (!f) {
    err = "--set " + s + ": unknown field '" + name + "' (kernel/control_fields.hpp)";
    return false;
  }
  out.field = *f;
  if (auto e = keel::kernel::enum_value(*f, value)) {
    out.value = *e;
    return true;
  }
  try {
    size_t used = 0;
    out.value = std::stod(value, &used);
    if (used != value.size()) throw std::invalid_argument(value);
  } catch (const std::exception&) {
    err = "--set " + s + ": '" + value + "' is not a number or a value name of " + name;
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"keel-panel: publish authenticated crew inputs over DDS (rt/keel/control_input)"};
  std::string key_file, key_hex;
  unsigned station = 0;
  std::vector<std::string> claims, sets;
  std::string role_name;
  uint64_t counter = 0;
  double heartbeat_for = 0, wait_s = 10;
  bool tamper = false;
  uint32_t domain = 0;
  double flood_rate = -1, flood_for = 0;
  double heartbeat_hz = 10;
  app.add_option("--key-file", key_file, "Crew key file (kernel/crew/README.md)");
  app.add_option("--key", key_hex, "Sign with this AES-128 key (32 hex digits) instead");
  app.add_option("--station", station, "Station id (1..253)")->required()->check(CLI::Range(1, 253));
  app.add_option("--claim", claims, "Claim these roles first (helmsman, ood, weapons)");
  app.add_option("--role", role_name, "Role the control input is labelled with");
  app.add_option("--set", sets, "FIELD=VALUE of the control input (repeatable)");
  app.add_option("--counter", counter, "First freshness counter (default: wall clock in us)");
  app.add_option("--heartbeat-for", heartbeat_for,
                 "Then send heartbeats for S seconds (SIGINT/SIGTERM ends them early)");
  // 10 Hz as the CAN consoles: ten chances per 1 s heartbeat timeout. At 2 Hz a flood that
  // costs the transport a few lost datagrams (resent by the reliable protocol, late) lost the
  // helm (issue 15 item 6: a heartbeat arrived 1.1 s late under a 45,000/s flood).
  app.add_option("--heartbeat-hz", heartbeat_hz, "Heartbeat rate (default 10 Hz, as the CAN consoles)")
      ->check(CLI::Range(0.5, 100.0));
  app.add_option("--wait", wait_s, "Wait this long for a Keel to match (default 10 s)");
  app.add_flag("--tamper", tamper, "Flip a bit of every MAC (the input must be refused)");
  app.add_option("--domain", domain, "DDS domain id (default 0)")->check(CLI::Range(0, 232));
  app.add_option("--flood", flood_rate, "Publish the control input RATE times a second (0: flat out), forged with "
                                        "--key or --tamper (hostile testing)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--flood-for", flood_for, "How long to flood, seconds (default 0)")->check(CLI::Range(0.0, 3600.0));
  keel::app::cli_conventions(app, "keel-panel");
  if (const int rc = keel::app::parse_cli(app, argc, argv, "keel-panel"); rc >= 0) return rc;
  const auto sid = static_cast<crew::StationId>(station);

  crew::Key key{};
  std::string err;
  if (!key_hex.empty()) {
    if (!crew::parse_key(key_hex, key)) {
      std::cerr << "keel-panel: --key: expected 32 hex digits\n";
      return 2;
    }
  } else if (!key_file.empty()) {
    std::vector<crew::StationKey> keys;
    if (!keel::config::read_key_file(key_file, keys, err)) {
      std::cerr << "keel-panel: " << err << '\n';
      return 3;
    }
    bool found = false;
    for (const auto& k : keys) {
      if (k.id == sid) {
        key = k.key;
        found = true;
      }
    }
    if (!found) {
      std::cerr << "keel-panel: " << key_file << ": no key for station " << station << '\n';
      return 3;
    }
  } else {
    std::cerr << "keel-panel: --key-file or --key is required\n";
    return 2;
  }
  crew::Signer signer;
  if (!signer.configure(sid, key, err)) {
    std::cerr << "keel-panel: " << err << '\n';
    return 3;
  }
  if (counter == 0) {
    counter = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
  }
  signer.set_counter(counter - 1);

  std::vector<crew::CrewMessage> msgs;
  if (!claims.empty()) {
    crew::CrewMessage m;
    m.type = crew::MessageType::kClaim;
    m.station = sid;
    m.role = crew::kNoRole;
    for (const auto& c : claims) {
      const auto r = crew::role_by_name(c);
      if (!r) {
        std::cerr << "keel-panel: --claim " << c << ": unknown role (helmsman, ood, weapons)\n";
        return 2;
      }
      m.roles.add(*r);
    }
    m.count = static_cast<uint8_t>(m.roles.size());
    msgs.push_back(m);
  }
  if (!sets.empty()) {
    crew::CrewMessage m;
    m.type = crew::MessageType::kControl;
    m.station = sid;
    m.role = crew::kNoRole;
    if (!role_name.empty()) {
      const auto r = crew::role_by_name(role_name);
      if (!r) {
        std::cerr << "keel-panel: --role " << role_name << ": unknown role\n";
        return 2;
      }
      m.role = static_cast<uint8_t>(*r);
    }
    for (const auto& s : sets) {
      if (m.count >= crew::CrewMessage::kMaxFields) break;
      if (!parse_set(s, m.fields[m.count], err)) {
        std::cerr << "keel-panel: " << err << '\n';
        return 2;
      }
      ++m.count;
    }
    msgs.push_back(m);
  }

  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  auto pub = keel::net::dds::ControlPublisher::create(domain, err);
  if (!pub) {
    std::cerr << "keel-panel: " << err << '\n';
    return 4;
  }
  if (!pub->wait_for_reader(wait_s)) {
    std::cerr << "keel-panel: no Keel subscribed to rt/keel/control_input within " << wait_s << " s\n";
    return 1;
  }
  auto send = [&](crew::CrewMessage m) -> bool {
    m.counter = signer.next_counter();
    std::array<uint8_t, crew::kWireMaxBytes> buf{};
    const size_t n = crew::encode_wire(m, signer, buf);
    if (n == 0) {
      std::cerr << "keel-panel: cannot encode the message (ids or sizes)\n";
      return false;
    }
    if (tamper) buf[n - 1] ^= 0x01;
    if (!pub->publish(std::span<const uint8_t>(buf.data(), n), err)) {
      std::cerr << "keel-panel: " << err << '\n';
      return false;
    }
    std::cout << "{\"type\":" << static_cast<int>(m.type) << ",\"station\":" << station
              << ",\"role\":" << static_cast<int>(m.role) << ",\"counter\":" << m.counter
              << ",\"bytes\":" << n << (tamper ? ",\"tampered\":true" : "") << "}" << std::endl;
    return true;
  };
  if (flood_rate >= 0) {
    if (sets.empty()) {
      std::cerr << "keel-panel: --flood needs a control input (--set)\n";
      return 2;
    }
    crew::CrewMessage m = msgs.back();
    uint64_t written = 0, errors = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double elapsed = 0;
    while (g_stop == 0 && (elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) <
                              flood_for) {
      // Paced against the clock: as many as RATE x elapsed allows, then a 1 ms pause.
      const auto due = flood_rate > 0 ? static_cast<uint64_t>(flood_rate * elapsed) + 1 : written + 256;
      while (written < due) {
        m.counter = signer.next_counter();
        std::array<uint8_t, crew::kWireMaxBytes> buf{};
        const size_t n = crew::encode_wire(m, signer, buf);
        if (n == 0) return 4;
        if (tamper) buf[n - 1] ^= 0x01;
        if (!pub->publish(std::span<const uint8_t>(buf.data(), n), err)) ++errors;
        ++written;
      }
      if (flood_rate > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // pacing a sender
    }
    std::cout << "{\"flood_written\":" << written << ",\"seconds\":" << elapsed << ",\"write_errors\":" << errors
              << "}" << std::endl;
    return 0;
  }
  for (const auto& m : msgs) {
    if (!send(m)) return 4;
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (g_stop == 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < heartbeat_for) {
    // The period in slices of at most 50 ms, so a stop signal is seen at once.
    const auto next = std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(1.0 / heartbeat_hz));
    while (g_stop == 0 && std::chrono::steady_clock::now() < next) {
      std::this_thread::sleep_until(std::min(next, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
    }
    if (g_stop != 0) break;
    crew::CrewMessage hb;
    hb.type = crew::MessageType::kHeartbeat;
    hb.station = sid;
    hb.role = crew::kNoRole;
    if (!send(hb)) return 4;
  }
  if (!pub->wait_for_acks(5.0)) {
    std::cerr << "keel-panel: not every sample was acknowledged within 5 s\n";
    return 1;
  }
  return 0;
}
