// libFuzzer target: the crew key-file reader (config/key_file.cpp, read_key_file: the loader
// `keel keygen`, `keel check-config`, keel run's crew configuration and the console tools
// use), one key file per input. read_key_file takes a path (it checks the file type and
// the owner-only mode before it parses), so each input is written to one owner-only file
// in a private directory made at start-up and read back through the real path.
// Invariants, no sanitizer report, and:
//  - refused: a non-empty error whose every line names the file ("PATH:LINE: key: what" or
//    "PATH: what"), and the output vector untouched;
//  - accepted: 1..kMaxStations stations, ids in 1..253 and distinct, keys not weak and
//    distinct; and writing the keys back (write_key_file, as
//    `keel keygen` would) and reading them again gives the same stations.
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "config/key_file.hpp"

namespace {
using namespace keel;
namespace crew = keel::kernel::crew;

std::string g_dir;
std::string g_path;
std::string g_back;
int g_fd = -1;

void trap_unless(bool ok) {
  if (!ok) __builtin_trap();
}

// Every line of a refusal names the file the reader was given.
void check_error(const std::string& error, const std::string& path) {
  trap_unless(!error.empty());
  size_t at = 0;
  while (at < error.size()) {
    size_t end = error.find('\n', at);
    if (end == std::string::npos) end = error.size();
    if (end > at) trap_unless(error.compare(at, path.size() + 1, path + ":") == 0);
    at = end + 1;
  }
}

void check_keys(const std::vector<crew::StationKey>& keys) {
  trap_unless(!keys.empty() && keys.size() <= crew::kMaxStations);
  for (size_t i = 0; i < keys.size(); ++i) {
    trap_unless(keys[i].id >= 1 && keys[i].id <= 253);
    trap_unless(!config::weak_key(keys[i].key));
    for (size_t j = 0; j < i; ++j)
      trap_unless(keys[j].id != keys[i].id && keys[j].key != keys[i].key);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ =
      std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/keel-fuzz-keys.XXXXXX";
  if (::mkdtemp(templ.data()) == nullptr) std::abort();
  g_dir = templ;
  g_path = g_dir + "/keys.toml";
  g_back = g_dir + "/back.toml";
  g_fd = ::open(g_path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (g_fd < 0) std::abort();
  std::atexit([] {
    ::close(g_fd);
    ::unlink(g_path.c_str());
    ::unlink(g_back.c_str());
    ::rmdir(g_dir.c_str());
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (::ftruncate(g_fd, 0) != 0) std::abort();
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pwrite(g_fd, data + done, size - done, static_cast<off_t>(done));
    if (n <= 0) std::abort();
    done += static_cast<size_t>(n);
  }
  std::vector<crew::StationKey> keys{crew::StationKey{7, "sentinel", {}}};
  std::string error;
  if (!config::read_key_file(g_path, keys, error)) {
    check_error(error, g_path);
    trap_unless(keys.size() == 1 && keys[0].id == 7 && keys[0].name == "sentinel");  // untouched
    return 0;
  }
  trap_unless(error.empty());
  check_keys(keys);
  // What was accepted survives `keel keygen`'s writer unchanged, when the writer can
  // express the names (it refuses quotes, backslashes and newlines in a name).
  std::string werr;
  if (!config::write_key_file(g_back, keys, werr)) {
    bool awkward_name = false;
    for (const auto& k : keys)
      awkward_name |= k.name.find_first_of("\"\\\n\r") != std::string::npos;
    trap_unless(awkward_name);
    return 0;
  }
  std::vector<crew::StationKey> back;
  std::string rerr;
  trap_unless(config::read_key_file(g_back, back, rerr));
  trap_unless(back.size() == keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    trap_unless(back[i].id == keys[i].id && back[i].name == keys[i].name &&
                back[i].key == keys[i].key);
  }
  return 0;
}
