// Shared invariant of the loader targets (tools/fuzz/): every problem a loader reports
// names the file it read ("fuzz.toml:LINE: key: what"), never a bare message, and is one
// line (no newline of the file's text inside it: the key_file target's first find).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "config/toml_reader.hpp"

namespace keel::fuzz {

inline constexpr const char* kFuzzFile = "fuzz.toml";

inline void check_diagnostics(const config::Diagnostics& diag) {
  const std::string prefix = std::string(kFuzzFile) + ":";
  for (const std::string& line : diag.lines()) {
    if (line.compare(0, prefix.size(), prefix) != 0) __builtin_trap();
    if (line.find_first_of("\n\r") != std::string::npos) __builtin_trap();
  }
}

inline std::string text_of(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace keel::fuzz
