#include "kernel/crew/scenario_crew.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace keel::kernel::crew {
namespace {

int64_t to_ns(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

// A message to sign, in time order.
struct Pending {
  int64_t at_ns;
  size_t order;  // insertion order (stable)
  CrewMessage msg;
  Tamper tamper;
  std::vector<double> replay_at_s;
};

}  // namespace

bool build_crew_inputs(const ScenarioCrew& sc, const CrewConfig& crew, double duration_s,
                       const std::string& file, std::vector<TimedInput>& out, std::string& error) {
  std::vector<Pending> pending;
  std::map<StationId, int64_t> first_ns;    // first message of each authenticated station
  std::map<StationId, int64_t> silence_ns;  // when it goes silent
  size_t seq = 0;
  auto note_station = [&](StationId s, int64_t at, Tamper t) {
    if (s == kScenarioStation || t == Tamper::kUnknownKey) return;
    auto it = first_ns.find(s);
    if (it == first_ns.end() || at < it->second) first_ns[s] = at;
  };
  for (const auto& o : sc.orders) {
    CrewMessage m;
    m.type = MessageType::kControl;
    m.station = o.station;
    m.role = o.role;
    m.count = static_cast<uint8_t>(std::min(o.fields.size(), m.fields.size()));
    for (size_t i = 0; i < m.count; ++i) m.fields[i] = o.fields[i];
    if (o.station == kScenarioStation) {
      TimedInput ti{to_ns(o.t_s), InputKind::kOrder, std::vector<uint8_t>(4 + 9 * size_t{m.count})};
      ti.bytes.resize(encode_order(m, ti.bytes));
      out.push_back(std::move(ti));
      continue;
    }
    note_station(o.station, to_ns(o.t_s), o.tamper);
    pending.push_back({to_ns(o.t_s), seq++, m, o.tamper, o.replay_at_s});
  }
  for (const auto& c : sc.claims) {
    CrewMessage m;
    m.type = c.op;
    m.station = c.station;
    m.roles = c.roles;
    m.target = c.target;
    if (c.station == kScenarioStation) {
      TimedInput ti{to_ns(c.t_s), InputKind::kClaim, std::vector<uint8_t>(16)};
      ti.bytes.resize(encode_claim(m, ti.bytes));
      out.push_back(std::move(ti));
      continue;
    }
    note_station(c.station, to_ns(c.t_s), c.tamper);
    pending.push_back({to_ns(c.t_s), seq++, m, c.tamper, {}});
  }
  for (const auto& f : sc.faults) {
    TimedInput ti{to_ns(f.t_s), InputKind::kFault, std::vector<uint8_t>(3)};
    const StationId st = f.type == FaultType::kSilenceStation ? f.silence_station : kScenarioStation;
    ti.bytes.resize(encode_fault(Fault{f.type, st}, ti.bytes));
    out.push_back(std::move(ti));
    if (f.type != FaultType::kSilenceStation) continue;
    auto it = silence_ns.find(f.silence_station);
    if (it == silence_ns.end() || to_ns(f.t_s) < it->second) silence_ns[f.silence_station] = to_ns(f.t_s);
  }
  // Heartbeats of every authenticated station, from its first message until silenced.
  const int64_t end_ns = to_ns(duration_s);
  const int64_t period_ns = to_ns(crew.scenario_heartbeat_period_s);
  for (const auto& [s, from] : first_ns) {
    const auto sil = silence_ns.find(s);
    const int64_t until = sil == silence_ns.end() ? end_ns : std::min(end_ns, sil->second);
    for (int64_t t = from + period_ns / 2; t < until; t += period_ns) {
      CrewMessage m;
      m.type = MessageType::kHeartbeat;
      m.station = s;
      pending.push_back({t, seq++, m, Tamper::kNone, {}});
    }
  }
  // Sign in time order, one counter per station.
  std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
    return a.at_ns != b.at_ns ? a.at_ns < b.at_ns : a.order < b.order;
  });
  std::map<StationId, std::unique_ptr<Signer>> signers;
  std::map<StationId, std::unique_ptr<Signer>> strangers;
  auto signer_for = [&](StationId s, Tamper t) -> Signer* {
    auto& table = t == Tamper::kUnknownKey ? strangers : signers;
    auto it = table.find(s);
    if (it != table.end()) return it->second.get();
    Key k{};
    bool found = false;
    if (t != Tamper::kUnknownKey) {
      for (const auto& sk : crew.keys) {
        if (sk.id == s) {
          k = sk.key;
          found = true;
        }
      }
      if (!found && !crew.bench_mode) {
        error = file + ": station " + std::to_string(s) + " has no key in the crew key file " +
                (crew.keys_loaded ? crew.keys_path : std::string("(none loaded: ") + crew.keys_path + ")") +
                "; create one with `keel keygen PATH --station " + std::to_string(s) +
                "` and pass --crew-keys PATH";
        return nullptr;
      }
    } else {
      // A key Keel does not have: fixed (so reruns produce the same bytes), never a real key.
      for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(0xA5 ^ (s + 31 * i));
    }
    auto sg = std::make_unique<Signer>();
    std::string e;
    if (!sg->configure(s, k, e)) {
      error = file + ": " + e;
      return nullptr;
    }
    Signer* p = sg.get();
    table[s] = std::move(sg);
    return p;
  };
  for (auto& p : pending) {
    if (const auto sil = silence_ns.find(p.msg.station); sil != silence_ns.end() && p.at_ns >= sil->second &&
                                                          p.msg.type == MessageType::kHeartbeat) {
      continue;
    }
    Signer* s = signer_for(p.msg.station, p.tamper);
    if (s == nullptr) return false;
    p.msg.counter = s->next_counter();
    TimedInput ti{p.at_ns, InputKind::kControlInput, std::vector<uint8_t>(kWireMaxBytes)};
    const size_t n = encode_wire(p.msg, *s, ti.bytes);
    if (n == 0) {
      error = file + ": station " + std::to_string(p.msg.station) + ": cannot encode a crew message";
      return false;
    }
    ti.bytes.resize(n);
    if (p.tamper == Tamper::kForgeMac) ti.bytes[n - 1] ^= 0x01;
    for (double r : p.replay_at_s) out.push_back({to_ns(r), InputKind::kControlInput, ti.bytes});
    out.push_back(std::move(ti));
  }
  std::stable_sort(out.begin(), out.end(), [](const TimedInput& a, const TimedInput& b) { return a.at_ns < b.at_ns; });
  return true;
}

}  // namespace keel::kernel::crew
