#include "hal/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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
