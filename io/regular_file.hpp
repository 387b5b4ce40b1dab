// Reading a file a user named, start-up only (never in the run phase): configuration,
// vehicle, scenario, crew key, candump and input-log files all come through here, so none
// of them can be made to read forever (/dev/zero), block (a named pipe opened with no
// writer) or exhaust memory (a huge file). Anything but a regular file is refused, and so
// is a file larger than the caller's limit, with an error that says which.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace keel::io {

// Size limits, per kind of file.
inline constexpr uint64_t kMaxTextFileBytes = 16ull << 20;      // TOML: config, vehicle, scenario, keys
inline constexpr uint64_t kMaxCandumpFileBytes = 512ull << 20;  // candump captures

// Reads the whole of `path` into `out`. False and `error` (without the path, which the
// caller puts first: "is a named pipe (FIFO), not a regular file", "20971520 bytes, over
// the 16777216-byte limit for a configuration file", "cannot open: No such file or
// directory") otherwise. `what` names the kind of file in the size error.
[[nodiscard]] bool read_regular_file(const std::string& path, uint64_t max_bytes, std::string_view what,
                                     std::string& out, std::string& error);

}  // namespace keel::io
