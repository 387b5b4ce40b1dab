// libFuzzer target: input-log replay, as `keel replay LOG` runs it (tools/keel/main.cpp
// cmd_replay): the log read and validated (kernel/input_log.cpp read_input_log), its
// recorded files and configuration unpacked (config::FileBundle::parse), the run
// configuration read (app/run_config.cpp), the replay topology built (app/topology.cpp)
// and run on the simulated clock, every logged input fed back (ReplaySource) and every
// tick's state hash checked (ReplayVerifier). The input is the log file itself; it is
// written to a memfd and read through /proc/self/fd like a regular file.
// Logs that would replay more than kMaxTicks ticks are read but not run (a long replay is
// not a defect; the fuzzer would only spend its time there).
// Invariants: no sanitizer report, no allocation in the replayed ticks.
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/run_config.hpp"
#include "app/topology.hpp"
#include "config/toml_reader.hpp"
#include "kernel/input_log.hpp"

namespace {
constexpr uint64_t kMaxTicks = 200;

int log_fd() {
  static const int fd = memfd_create("keel-fuzz-log", 0);
  if (fd < 0) __builtin_trap();
  return fd;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel;
  const int fd = log_fd();
  if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) __builtin_trap();
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  std::string err;
  const auto log = kernel::read_input_log(path, err);
  if (!log) {
    if (err.empty()) __builtin_trap();  // a refusal says why
    return 0;
  }
  if (log->ticks > kMaxTicks) return 0;
  for (const kernel::LogRecord& r : log->records) {
    if (r.header.tick > kMaxTicks) return 0;
  }
  config::FileBundle files;
  const auto text = files.parse(log->config_text, err);
  if (!text) return 0;
  config::Diagnostics diag;
  const app::RunConfig cfg = app::read_run_config(*text, "fuzz.log (recorded configuration)", files, diag);
  if (!diag.ok()) return 0;
  app::RunOptions opt;
  opt.mode = app::Mode::kReplay;
  opt.max_ticks = log->ticks != 0 ? log->ticks : kMaxTicks;
  opt.replay = &*log;
  auto topo = app::Topology::build(cfg, opt, files, diag);
  if (!topo) return 0;
  topo->freeze();
  const std::atomic<bool> stop{false};
  topo->run(stop);
  if (topo->kernel().ticks() > kMaxTicks + 1) __builtin_trap();
  if (topo->kernel().allocs_after_freeze().allocs != 0) __builtin_trap();
  return 0;
}
