// Status codes shared by the kernel's components.
#pragma once

#include <cstdint>

namespace keel {

enum class [[nodiscard]] Status : int {
  kOk = 0,
  kFull = 1,         // a bounded container or ring is full
  kEmpty = 2,        // nothing to read
  kInvalid = 3,      // malformed input (counted and reported by the caller)
  kUnsupported = 4,  // well-formed but not handled
  kIoError = 5,      // an OS call failed
  kDenied = 6,       // refused by policy (authority, authentication)
  kNotConfigured = 7,
};

// Process exit codes of every Keel executable (documented in README.md).
enum class ExitCode : int {
  kOk = 0,
  kUsage = 2,             // bad command line
  kBadConfiguration = 3,  // a configuration, scenario or log file is wrong
  kRuntimeFault = 4,      // something failed while running (I/O, replay divergence)
  kCheckFailed = 5,       // keel batch --check: a scenario's expectations were not met
};

}  // namespace keel
