// Process real-time set-up for the kernel thread: mlockall, SCHED_FIFO priority, CPU
// affinity. Each is configurable; when the host does not permit one (no CAP_SYS_NICE, a
// container, RLIMIT_MEMLOCK), the kernel runs without it and one clear warning says so.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace keel::hal {

struct RealtimeConfig {
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  int fifo_priority = 50;   // SCHED_FIFO priority 1..99; 0: leave the scheduler alone
  int cpu = -1;             // pin the kernel thread to this CPU; -1: no pinning
};

struct RealtimeResult {
  bool memory_locked = false;
  bool fifo = false;
  bool pinned = false;
  std::vector<std::string> refused;  // what the host refused, and why
  // Host services found running that delay a real-time process's wake-ups (see
  // host_interference); filled by the caller after apply_realtime.
  std::vector<std::string> host_interference;
  // One line for the log: "" when everything asked for was granted.
  [[nodiscard]] std::string warning() const;
  // One line for the log: "" when no interfering host service was found.
  [[nodiscard]] std::string host_warning() const;
};

// Host services that delay a real-time process's wake-ups, found by reading sysfs (read
// only, at start; `sysfs` is the mount point, a directory tree in tests). One line each:
//  - DAMON (mm/damon) kdamonds running with physical-address monitoring ("paddr"): each
//    sampling interval clears the accessed bit of one page per region through the reverse
//    map, flushing that page's translation in every process that maps it, memory-locked or
//    not. Measured on a 2-vCPU PVM guest (DAMON_RECLAIM-like pageout scheme, 500 ms
//    sampling): keel run's p99 wake-up lateness 1.45-7.9x cyclictest's on the same CPU with
//    it on, 0.84-1.19x with it off (tools/bench/dds_rt_bench.sh, same minutes).
// Values from sysfs are not trusted: a name outside [a-z_] prints as "?", a number that
// does not parse is left out.
[[nodiscard]] std::vector<std::string> host_interference(const std::string& sysfs = "/sys");

// Applies to the calling thread (call it on the kernel thread before freeze). The memory
// lock is the process's: when lock_memory_early() already took it (`locked`), it is not
// taken again (a second mlockall walks every mapping again), only reported.
RealtimeResult apply_realtime(const RealtimeConfig& cfg, const RealtimeResult* locked = nullptr);

// mlockall(MCL_CURRENT | MCL_FUTURE) now, before the configure phase allocates: every later
// mapping is then populated when it is made, in one pass, instead of one page fault per
// page as the constructors first touch their tables (start-up). Locks what the run would
// lock anyway (the lock covers the whole process either way). Result: memory_locked or the
// refusal; pass it to apply_realtime.
RealtimeResult lock_memory_early(const RealtimeConfig& cfg);

// The stack size of every thread created after this call without its own attributes
// (std::thread, Cyclone DDS's threads): glibc's default is RLIMIT_STACK, 8 MB, and under
// mlockall every byte of it is resident. Keel's threads keep their buffers in their
// objects, not on the stack. Call it first in main, before any thread exists.
inline constexpr size_t kThreadStackBytes =
#if defined(KEEL_SAN)
    2u << 20;  // sanitizers' instrumentation and fake stacks need more
#else
    256u << 10;
#endif
bool set_default_thread_stack(size_t bytes, std::string& error);

// Resident memory of this process now and at its peak (/proc/self/status VmRSS, VmHWM).
struct MemoryUse {
  double rss_mb = 0;
  double peak_rss_mb = 0;
};
[[nodiscard]] MemoryUse memory_use();

}  // namespace keel::hal
