// keel-cantool: Keel's CAN catalogue and buses from the command line (built from the
// generated tables, so it always speaks panels_can/keel_consoles.dbc).
//
//   keel-cantool list                                  messages and signals
//   keel-cantool encode MSG [sig=value...] [--station N] [--key-file F --counter C]
//                                                      one frame in cansend syntax (ID#HEX);
//                                                      with a key file, freshness and MAC
//                                                      are computed as the station's console
//                                                      would (SecOC, crew keys)
//   keel-cantool decode ID#HEX                         the signals of one frame
//   keel-cantool log --key-file F [--iface vcan0] < SCRIPT > FILE.log
//                                                      a candump log of authenticated frames:
//                                                      SCRIPT lines "T_MS MSG STATION sig=v ..."
//                                                      (counters per station from 1, or
//                                                      --counter-base); modifiers: bad_mac,
//                                                      counter=N, raw=ID#HEX (no signals)
//   keel-cantool play --can SPEC FILE.log [--record OUT.log --linger S]
//                                                      canplayer for any Keel backend (and
//                                                      candump of what comes back meanwhile)
//   keel-cantool dump --can SPEC [--seconds S] [--decode]
//                                                      candump for any Keel backend
//   keel-cantool vectors < FILE                        for the canmatrix test: each line
//                                                      "MSG sig=value ..." -> hex bytes
// Values are physical (DBC units) or a VAL_ name ("eot=ahead_full").
// Exit codes: 0 ok, 2 usage, 3 bad input (the message says what and where), 4 I/O failure.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/cli.hpp"

#include "hal/can/can_port.hpp"
#include "hal/can/candump.hpp"
#include "config/key_file.hpp"
#include "kernel/crew/auth.hpp"
#include "panels_can/codec.hpp"
#include "panels_can/console_frames.hpp"
#include "panels_can/keel_consoles.hpp"

namespace {

using namespace keel;
using namespace keel::panels_can;
namespace crew = keel::kernel::crew;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

const Catalogue& cat() { return dbc::kCatalogue; }

std::string hex_bytes(std::span<const uint8_t> b) {
  std::string s;
  char buf[3];
  for (uint8_t v : b) {
    std::snprintf(buf, sizeof buf, "%02x", v);
    s += buf;
  }
  return s;
}

bool parse_assignments(const MessageDef& m, const std::vector<std::string>& args,
                       std::vector<std::pair<int, double>>& out, std::string& error) {
  for (const std::string& a : args) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos) {
      error = "'" + a + "': expected signal=value";
      return false;
    }
    const std::string name = a.substr(0, eq);
    const std::string value = a.substr(eq + 1);
    const int idx = signal_index(m, name);
    if (idx < 0) {
      error = std::string(m.name) + " has no signal '" + name + "'";
      return false;
    }
    double v = 0;
    if (!parse_value(m.signals[static_cast<size_t>(idx)], value, v)) {
      error = std::string(m.name) + "." + name + ": '" + value + "' is not a number or a value name";
      return false;
    }
    out.emplace_back(idx, v);
  }
  return true;
}

// Builds one frame of `m` for `station` with `values`; signs it when `signer` is given.
bool build_frame(const MessageDef& m, uint8_t station, const std::vector<std::pair<int, double>>& values,
                 crew::Signer* signer, uint64_t counter, bool bad_mac, hal::CanFrame& out, std::string& err) {
  ConsoleFrameBuilder b(m, station);
  for (auto [idx, v] : values) {
    const SignalDef& s = m.signals[static_cast<size_t>(idx)];
    if (!b.set(static_cast<size_t>(idx), v)) {
      err = std::string(m.name) + "." + std::string(s.name) + ": " + std::to_string(v) + " is outside [" +
            std::to_string(s.min) + ", " + std::to_string(s.max) + "]";
      return false;
    }
  }
  if (signer != nullptr && m.auth == AuthKind::kClassic) {
    if (!sign_classic(b, *signer, counter)) {
      err = "cannot compute the MAC (OpenSSL)";
      return false;
    }
  }
  out = b.frame();
  if (bad_mac && m.mac_index >= 0) {
    const SignalDef& ms = m.signals[static_cast<size_t>(m.mac_index)];
    out.data[ms.start_bit / 8] ^= 0x5A;  // a forged MAC: the key is not known
  }
  return true;
}

struct Keys {
  std::vector<crew::StationKey> keys;
  std::map<uint8_t, std::unique_ptr<crew::Signer>> signers;
  crew::Signer* signer(uint8_t station, std::string& err) {
    auto it = signers.find(station);
    if (it != signers.end()) return it->second.get();
    for (const auto& k : keys) {
      if (k.id == station) {
        auto s = std::make_unique<crew::Signer>();
        if (!s->configure(station, k.key, err)) return nullptr;
        return (signers[station] = std::move(s)).get();
      }
    }
    err = "station " + std::to_string(station) + " has no key in the key file";
    return nullptr;
  }
};

int cmd_list() {
  for (const MessageDef& m : cat().messages) {
    std::printf("%03X %-16s %2u bytes %5u ms  role %-8.*s auth %s%s\n", m.id, std::string(m.name).c_str(),
                m.dlc, m.cycle_ms, static_cast<int>(m.role_name.size()), m.role_name.data(),
                m.auth == AuthKind::kClassic ? "classic" : m.auth == AuthKind::kFd ? "fd" : "none",
                m.station_in_id ? "  (+station)" : "");
    for (const SignalDef& s : m.signals) {
      std::printf("      %-28.*s %2u|%-2u %s%s (%g,%g) [%g|%g] %.*s\n", static_cast<int>(s.name.size()),
                  s.name.data(), s.start_bit, s.length, s.order == ByteOrder::kIntel ? "@1" : "@0",
                  s.is_signed ? "-" : "+", s.factor, s.offset, s.min, s.max,
                  static_cast<int>(s.unit.size()), s.unit.data());
    }
  }
  return 0;
}

int cmd_vectors() {
  std::string line;
  int n = 0;
  int rc = 0;
  while (std::getline(std::cin, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string name;
    in >> name;
    std::vector<std::string> args;
    for (std::string a; in >> a;) args.push_back(a);
    const MessageDef* m = find_message_by_name(cat(), name);
    std::string err;
    std::vector<std::pair<int, double>> values;
    if (m == nullptr) err = "unknown message '" + name + "'";
    if (m != nullptr && !parse_assignments(*m, args, values, err)) m = nullptr;
    std::array<uint8_t, 64> data{};
    if (m != nullptr) {
      for (auto [idx, v] : values) {
        const SignalDef& s = m->signals[static_cast<size_t>(idx)];
        if (encode_signal({data.data(), m->dlc}, s, v) != EncodeStatus::kOk) {
          err = std::string(m->name) + "." + std::string(s.name) + ": value out of range";
          m = nullptr;
          break;
        }
      }
    }
    if (m == nullptr) {
      std::cout << "error stdin:" << n << ": " << err << '\n';
      rc = 3;
      continue;
    }
    std::cout << hex_bytes({data.data(), m->dlc}) << '\n';
  }
  return rc;
}

std::string decode_text(const hal::CanFrame& f) {
  const MessageDef* m = find_message(cat(), f.id, f.extended());
  if (m == nullptr || f.error()) return "";
  std::string s(m->name);
  if (m->station_in_id) s += " station=" + std::to_string(f.id & kStationMask);
  for (const SignalDef& sig : m->signals) {
    s += ' ';
    s += sig.name;
    s += '=';
    s += format_value(sig, get_raw(f.payload(), sig));
  }
  return s;
}

int cmd_decode(const std::string& text) {
  hal::CanFrame f;
  std::string err;
  if (!hal::parse_cansend(text, f, err)) {
    std::cerr << "keel-cantool decode: " << err << '\n';
    return 3;
  }
  const std::string d = decode_text(f);
  if (d.empty()) {
    std::cerr << "keel-cantool decode: id " << std::hex << f.id << " is not in the catalogue\n";
    return 3;
  }
  std::cout << d << '\n';
  return 0;
}

int cmd_log(const std::string& key_file, const std::string& iface, uint64_t counter_base, double t0_s) {
  Keys keys;
  std::string err;
  if (!key_file.empty() && !keel::config::read_key_file(key_file, keys.keys, err)) {
    std::cerr << "keel-cantool log: " << err << '\n';
    return 3;
  }
  std::map<uint8_t, uint64_t> counters;
  std::string line;
  int n = 0;
  const auto t0_ns = static_cast<int64_t>(t0_s * 1e9);
  while (std::getline(std::cin, line)) {
    ++n;
    const size_t hash = line.find('#');
    if (line.empty() || (hash != std::string::npos && line.find_first_not_of(" \t") == hash)) continue;
    std::istringstream in(line);
    double t_ms = 0;
    std::string name;
    int station = 0;
    if (!(in >> t_ms >> name)) {
      std::cerr << "keel-cantool log: stdin:" << n << ": expected 'T_MS MESSAGE STATION signal=value ...'\n";
      return 3;
    }
    hal::CanFrame f;
    if (name.rfind("raw=", 0) == 0) {
      if (!hal::parse_cansend(name.substr(4), f, err)) {
        std::cerr << "keel-cantool log: stdin:" << n << ": " << err << '\n';
        return 3;
      }
    } else {
      if (!(in >> station) || station < 0 || station > 15) {
        std::cerr << "keel-cantool log: stdin:" << n << ": station must be 0..15\n";
        return 3;
      }
      const MessageDef* m = find_message_by_name(cat(), name);
      if (m == nullptr) {
        std::cerr << "keel-cantool log: stdin:" << n << ": unknown message '" << name << "'\n";
        return 3;
      }
      std::vector<std::string> args;
      bool bad_mac = false;
      bool unsigned_frame = false;
      uint64_t counter = 0;
      for (std::string a; in >> a;) {
        if (a == "bad_mac") {
          bad_mac = true;
        } else if (a == "unsigned") {
          unsigned_frame = true;
        } else if (a.rfind("counter=", 0) == 0) {
          counter = std::stoull(a.substr(8));
        } else {
          args.push_back(a);
        }
      }
      std::vector<std::pair<int, double>> values;
      if (!parse_assignments(*m, args, values, err)) {
        std::cerr << "keel-cantool log: stdin:" << n << ": " << err << '\n';
        return 3;
      }
      const auto st = static_cast<uint8_t>(station);
      crew::Signer* signer = nullptr;
      if (!unsigned_frame && m->auth == AuthKind::kClassic && !key_file.empty()) {
        signer = keys.signer(st, err);
        if (signer == nullptr) {
          std::cerr << "keel-cantool log: stdin:" << n << ": " << err << '\n';
          return 3;
        }
      }
      if (counter == 0) {
        auto [it, fresh] = counters.try_emplace(st, counter_base);
        counter = ++it->second;
      } else {
        counters[st] = counter;
      }
      if (!build_frame(*m, st, values, signer, counter, bad_mac, f, err)) {
        std::cerr << "keel-cantool log: stdin:" << n << ": " << err << '\n';
        return 3;
      }
    }
    char buf[hal::kCandumpLineMax];
    const auto t_ns = t0_ns + static_cast<int64_t>(t_ms * 1e6);
    const size_t k = hal::format_candump_line(t_ns, iface, f, buf);
    std::cout.write(buf, static_cast<std::streamsize>(k));
  }
  return 0;
}

std::unique_ptr<hal::CanPort> open_port(const std::string& spec, std::string& err) {
  hal::CanSpec s;
  if (!hal::parse_can_spec(spec, s, err)) return nullptr;
  auto port = hal::make_can_port(s);
  hal::CanPortConfig cfg;
  if (!port->open(cfg, err)) return nullptr;
  return port;
}

// Writes what `port` has received to `out` (candump log format), if open.
void record(hal::CanPort& port, std::FILE* out) {
  std::array<hal::RxFrame, 64> rx{};
  for (size_t n; (n = port.receive(rx)) > 0;) {
    for (size_t i = 0; i < n && out != nullptr; ++i) {
      char buf[hal::kCandumpLineMax];
      const size_t k = hal::format_candump_line(rx[i].rx_time_ns, port.name(), rx[i].frame, buf);
      std::fwrite(buf, 1, k, out);
    }
  }
}

int cmd_play(const std::string& spec, const std::string& file, const std::string& record_path, double linger_s) {
  std::vector<hal::CandumpRecord> recs;
  std::string err;
  if (!hal::read_candump_file(file, recs, err)) {
    std::cerr << "keel-cantool play: " << err << '\n';
    return 3;
  }
  auto port = open_port(spec, err);
  if (!port) {
    std::cerr << "keel-cantool play: " << err << '\n';
    return 4;
  }
  std::FILE* rec = nullptr;
  if (!record_path.empty() && (rec = std::fopen(record_path.c_str(), "w")) == nullptr) {
    std::cerr << "keel-cantool play: cannot write " << record_path << '\n';
    return 4;
  }
  const auto start = std::chrono::steady_clock::now();
  const int64_t t0 = recs.empty() ? 0 : recs.front().t_ns;
  size_t sent = 0;
  for (const auto& r : recs) {
    if (g_stop) break;
    const auto due = start + std::chrono::nanoseconds(r.t_ns - t0);
    while (std::chrono::steady_clock::now() < due && !g_stop) {
      record(*port, rec);
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          std::chrono::milliseconds(2), due - std::chrono::steady_clock::now()));
    }
    for (int tries = 0; tries < 1000; ++tries) {
      if (port->send({&r.frame, 1}) == 1) {
        ++sent;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger_s);
  while (std::chrono::steady_clock::now() < end && !g_stop) {
    record(*port, rec);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  record(*port, rec);
  if (rec != nullptr) std::fclose(rec);
  std::cerr << "keel-cantool play: sent " << sent << " of " << recs.size() << " frames on " << spec << '\n';
  return sent == recs.size() ? 0 : 4;
}

int cmd_dump(const std::string& spec, double seconds, bool decode) {
  std::string err;
  auto port = open_port(spec, err);
  if (!port) {
    std::cerr << "keel-cantool dump: " << err << '\n';
    return 4;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds > 0 ? seconds : 1e9);
  std::array<hal::RxFrame, 64> rx{};
  while (!g_stop && std::chrono::steady_clock::now() < end) {
    const size_t n = port->receive(rx);
    for (size_t i = 0; i < n; ++i) {
      char buf[hal::kCandumpLineMax];
      size_t k = hal::format_candump_line(rx[i].rx_time_ns, port->name(), rx[i].frame, buf);
      if (decode) {
        const std::string d = decode_text(rx[i].frame);
        if (!d.empty() && k > 0) {
          std::cout.write(buf, static_cast<std::streamsize>(k - 1));
          std::cout << "  " << d << '\n';
          continue;
        }
      }
      std::cout.write(buf, static_cast<std::streamsize>(k));
    }
    std::cout.flush();
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"keel-cantool: encode, decode, sign, play and dump Keel's console CAN frames "
               "(panels_can/keel_consoles.dbc)"};
  app.require_subcommand(1);
  auto* list = app.add_subcommand("list", "List the catalogue");
  std::string msg_name;
  std::vector<std::string> assigns;
  int station = 1;
  std::string key_file;
  uint64_t counter = 1;
  auto* enc = app.add_subcommand("encode", "Encode one frame (cansend syntax)");
  enc->add_option("MESSAGE", msg_name, "Message name")->required();
  enc->add_option("SIGNALS", assigns, "signal=value ...");
  enc->add_option("--station", station, "Station 1..15 (station-in-id messages)")->check(CLI::Range(0, 15));
  enc->add_option("--key-file", key_file, "Crew key file: compute freshness and MAC for the station");
  enc->add_option("--counter", counter, "Freshness counter to use with --key-file (default 1)");
  std::string frame_text;
  auto* dec = app.add_subcommand("decode", "Decode one frame given as ID#HEX");
  dec->add_option("FRAME", frame_text)->required();
  auto* vec = app.add_subcommand("vectors", "Encode test vectors from stdin (canmatrix test)");
  std::string log_keys, log_iface = "vcan0";
  uint64_t counter_base = 0;
  double t0_s = 1700000000.0;
  auto* log = app.add_subcommand("log", "Script on stdin -> candump log of authenticated frames on stdout");
  log->add_option("--key-file", log_keys, "Crew key file (frames unsigned without it)");
  log->add_option("--iface", log_iface, "Interface name written in the log (default vcan0)");
  log->add_option("--counter-base", counter_base, "Counters start after this value (default 0)");
  log->add_option("--t0", t0_s, "Wall-clock time of T_MS = 0 (default 1700000000)");
  std::string spec, file;
  auto* play = app.add_subcommand("play", "Play a candump log over a Keel CAN backend");
  play->add_option("--can", spec, "socketcan:IFACE | cannelloni:HOST:PORT[:LOCALPORT] | inproc")->required();
  play->add_option("FILE", file, "candump log")->required()->check(CLI::ExistingFile);
  std::string record_path;
  double linger_s = 0;
  play->add_option("--record", record_path, "Write the frames received meanwhile to this candump log");
  play->add_option("--linger", linger_s, "Keep recording this many seconds after the last frame");
  std::string dspec;
  double seconds = 0;
  bool decode = false;
  auto* dump = app.add_subcommand("dump", "Print frames received on a Keel CAN backend (candump log format)");
  dump->add_option("--can", dspec, "socketcan:IFACE | cannelloni:HOST:PORT[:LOCALPORT] | inproc")->required();
  dump->add_option("--seconds", seconds, "Stop after this long (default: until interrupted)");
  dump->add_flag("--decode", decode, "Append the decoded signals");
  keel::app::cli_conventions(app, "keel-cantool");
  if (const int rc = keel::app::parse_cli(app, argc, argv, "keel-cantool"); rc >= 0) return rc;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (*list) return cmd_list();
  if (*vec) return cmd_vectors();
  if (*dec) return cmd_decode(frame_text);
  if (*log) return cmd_log(log_keys, log_iface, counter_base, t0_s);
  if (*play) return cmd_play(spec, file, record_path, linger_s);
  if (*dump) return cmd_dump(dspec, seconds, decode);
  if (*enc) {
    const MessageDef* m = find_message_by_name(cat(), msg_name);
    if (m == nullptr) {
      std::cerr << "keel-cantool encode: unknown message '" << msg_name << "' (see keel-cantool list)\n";
      return 3;
    }
    std::vector<std::pair<int, double>> values;
    std::string err;
    if (!parse_assignments(*m, assigns, values, err)) {
      std::cerr << "keel-cantool encode: " << err << '\n';
      return 3;
    }
    Keys keys;
    crew::Signer* signer = nullptr;
    if (!key_file.empty()) {
      if (!keel::config::read_key_file(key_file, keys.keys, err) ||
          (signer = keys.signer(static_cast<uint8_t>(station), err)) == nullptr) {
        std::cerr << "keel-cantool encode: " << err << '\n';
        return 3;
      }
    }
    hal::CanFrame f;
    if (!build_frame(*m, static_cast<uint8_t>(station), values, signer, counter, false, f, err)) {
      std::cerr << "keel-cantool encode: " << err << '\n';
      return 3;
    }
    char buf[hal::kCandumpLineMax];
    const size_t n = hal::format_cansend(f, buf);
    std::cout << std::string(buf, n) << '\n';
    return 0;
  }
  return 2;
}
