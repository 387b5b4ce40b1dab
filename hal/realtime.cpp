#include "hal/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

namespace keel::hal {
namespace {
std::string errno_text(int e) { return std::generic_category().message(e); }
}  // namespace

std::string RealtimeResult::warning() const {
  if (refused.empty()) return {};
  std::string s = "warning: real-time set-up not permitted, running without it (";
  for (size_t i = 0; i < refused.size(); ++i) {
    if (i) s += "; ";
    s += refused[i];
  }
  s += "); deadlines may be missed under load";
  return s;
}

std::string RealtimeResult::host_warning() const {
  if (host_interference.empty()) return {};
  std::string s = "warning: host services delay real-time wake-ups (";
  for (size_t i = 0; i < host_interference.size(); ++i) {
    if (i) s += "; ";
    s += host_interference[i];
  }
  s += "); for real-time runs turn them off (docs/realtime-host.md)";
  return s;
}

namespace {
// The first line of a sysfs attribute, at most 64 characters; "" when unreadable.
std::string attr(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::string line;
  if (!f || !std::getline(f, line)) return {};
  if (line.size() > 64) line.resize(64);
  return line;
}
// A kernel identifier as printed by sysfs ([a-z_]+), else "?".
std::string ident(const std::string& v) {
  const bool ok = !v.empty() && std::all_of(v.begin(), v.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; });
  return ok ? v : "?";
}
// `s` as a whole decimal number (no sign, nothing after it); false when it is not one.
template <typename T>
bool whole_number(std::string_view s, T& out) {
  const auto [ptr, err] = std::from_chars(s.data(), s.data() + s.size(), out);
  return err == std::errc() && ptr == s.data() + s.size();
}
// Numbered subdirectories of `dir` (kdamonds/0, contexts/0, ...), in order.
std::vector<std::filesystem::path> numbered(const std::filesystem::path& dir) {
  std::vector<std::pair<unsigned, std::filesystem::path>> v;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    unsigned k = 0;
    if (whole_number(n, k) && it->is_directory(ec)) v.emplace_back(k, it->path());
  }
  std::sort(v.begin(), v.end());
  std::vector<std::filesystem::path> out;
  out.reserve(v.size());
  for (auto& e : v) out.push_back(e.second);
  return out;
}
}  // namespace

std::vector<std::string> host_interference(const std::string& sysfs) {
  std::vector<std::string> found;
  const std::filesystem::path kd = std::filesystem::path(sysfs) / "kernel/mm/damon/admin/kdamonds";
  for (const auto& d : numbered(kd)) {
    if (attr(d / "state") != "on") continue;
    for (const auto& c : numbered(d / "contexts")) {
      if (attr(c / "operations") != "paddr") continue;
      std::string line = "DAMON kdamond " + d.filename().string() + " samples physical memory";
      const std::string us = attr(c / "monitoring_attrs/intervals/sample_us");
      uint64_t v = 0;
      if (whole_number(us, v)) {
        line += " every " + (v % 1000 == 0 ? std::to_string(v / 1000) + " ms" : std::to_string(v) + " us");
      }
      std::string actions;
      for (const auto& sc : numbered(c / "schemes")) actions += (actions.empty() ? "" : ",") + ident(attr(sc / "action"));
      if (!actions.empty()) line += " (schemes: " + actions + ")";
      found.push_back(line);
    }
  }
  return found;
}

RealtimeResult lock_memory_early(const RealtimeConfig& cfg) {
  RealtimeResult r;
  if (cfg.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      r.refused.push_back(std::string("mlockall: ") + errno_text(errno));
    }
  }
  return r;
}

RealtimeResult apply_realtime(const RealtimeConfig& cfg, const RealtimeResult* locked) {
  RealtimeResult r;
  if (locked != nullptr) {
    r.memory_locked = locked->memory_locked;
    r.refused = locked->refused;
  } else if (cfg.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      r.refused.push_back(std::string("mlockall: ") + errno_text(errno));
    }
  }
  if (cfg.fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = cfg.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) {
      r.fifo = true;
    } else {
      r.refused.push_back("SCHED_FIFO priority " + std::to_string(cfg.fifo_priority) + ": " +
                          errno_text(rc));
    }
  }
  if (cfg.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<size_t>(cfg.cpu), &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (rc == 0) {
      r.pinned = true;
    } else {
      r.refused.push_back("CPU affinity " + std::to_string(cfg.cpu) + ": " + errno_text(rc));
    }
  }
  return r;
}

bool set_default_thread_stack(size_t bytes, std::string& error) {
  pthread_attr_t a;
  int rc = pthread_getattr_default_np(&a);
  if (rc == 0) {
    rc = pthread_attr_setstacksize(&a, bytes);
    if (rc == 0) rc = pthread_setattr_default_np(&a);
    (void)pthread_attr_destroy(&a);
  }
  if (rc != 0) {
    error = "thread stack size " + std::to_string(bytes) + ": " + errno_text(rc);
    return false;
  }
  return true;
}

MemoryUse memory_use() {
  MemoryUse m;
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return m;
  char line[256];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    long kb = 0;
    if (std::sscanf(line, "VmRSS: %ld kB", &kb) == 1) m.rss_mb = static_cast<double>(kb) / 1024.0;
    if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) m.peak_rss_mb = static_cast<double>(kb) / 1024.0;
  }
  std::fclose(f);
  return m;
}

}  // namespace keel::hal
