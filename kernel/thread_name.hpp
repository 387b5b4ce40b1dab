// Names the calling thread, so `top -H`, `ps -L`, `perf` and /proc/PID/task/TID/comm show
// who does what: keel-kernel, keel-dis-rx, keel-dis-tx, keel-dds-pub, keel-dds-sub,
// keel-can-io, keel-log, keel-csv (Linux allows 15 characters). Configure phase only.
#pragma once

#include <pthread.h>

namespace keel::kernel {

inline void name_this_thread(const char* name) noexcept {
  (void)pthread_setname_np(pthread_self(), name);  // best effort: a name is diagnostics only
}

}  // namespace keel::kernel
