// The crew key file, read and written at configure only (never in the run phase). The
// kernel receives the keys as plain kernel::crew::StationKey values; the file is read here.
#pragma once

#include <string>
#include <vector>

#include "kernel/crew/auth.hpp"

namespace keel::config {

// The key file (docs: kernel/crew/README.md "Key file"), read at configure:
//     format = "keel-crew-keys-1"
//     [[station]]
//     id = 1                      # 1..253 (0 is the internal scenario station)
//     name = "helm-console"
//     key = "00112233445566778899aabbccddeeff"   # AES-128, 32 hex digits
// The file must not be readable by group or others (like ssh keys); errors name
// file:line and key. Refused: anything but a regular file, a weak key (weak_key), two
// stations with the same key, a file with no [[station]]. Returns false with `error`
// (one line per problem).
[[nodiscard]] bool read_key_file(const std::string& path, std::vector<kernel::crew::StationKey>& out,
                                 std::string& error);
// A key refused as weak: every byte the same (all zero, all 0xff, ...). The loader also
// refuses two stations sharing a key, and a file with no station (issue 15 item 13).
[[nodiscard]] bool weak_key(const kernel::crew::Key& key) noexcept;
// Writes a key file (mode 0600) for `stations` with fresh random keys. For `keel keygen`
// and tests. False and `error` on failure.
[[nodiscard]] bool write_key_file(const std::string& path, const std::vector<kernel::crew::StationKey>& stations,
                                  std::string& error);

}  // namespace keel::config
