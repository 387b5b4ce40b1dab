#include "config/key_file.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <fstream>

#include "config/toml_reader.hpp"
#include "io/regular_file.hpp"

namespace keel::config {

bool weak_key(const kernel::crew::Key& key) noexcept {
  for (const uint8_t b : key) {
    if (b != key[0]) return false;
  }
  return true;  // every byte the same: all zero, all 0xff, ...
}

bool read_key_file(const std::string& path, std::vector<kernel::crew::StationKey>& out, std::string& error) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    error = path + ": cannot read the crew key file (create one with `keel keygen " + path + "`)";
    return false;
  }
  if (!S_ISREG(st.st_mode)) {  // before the permission check: a directory is not "too open"
    std::string text, why;
    (void)io::read_regular_file(path, io::kMaxTextFileBytes, "a crew key file", text, why);
    error = path + ": " + why;  // "is a directory, not a regular file", "is a named pipe (FIFO), ..."
    return false;
  }
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    error = path + ": permissions " + mode +
            " let group or others read the crew keys; allowed: owner only (chmod 600)";
    return false;
  }
  Diagnostics diag;
  auto doc = Document::parse_file(path, diag);
  if (!doc) {
    error = diag.ok() ? path + ": cannot read the crew key file" : diag.text();
    return false;
  }
  Table root = doc->root();
  (void)root.choice("format", {"keel-crew-keys-1"});
  std::vector<kernel::crew::StationKey> keys;
  for (auto& t : root.tables("station")) {
    kernel::crew::StationKey k;
    k.id = static_cast<kernel::crew::StationId>(t.integer("id", 1, 253));
    k.name = t.string("name", "station " + std::to_string(k.id));
    const std::string hex = t.string("key");
    if (t.has("key") && !kernel::crew::parse_key(hex, k.key)) {
      t.error("key", "not an AES-128 key; allowed: exactly 32 hex digits");
    } else if (t.has("key") && weak_key(k.key)) {
      t.error("key", "a weak key (every byte the same, e.g. all zero) authenticates nothing; "
                     "allowed: a random key (keel keygen)");
    } else if (t.has("key")) {
      for (const auto& prev : keys) {
        if (prev.key == k.key) {
          t.error("key", "the same key as station " + std::to_string(prev.id) +
                             " (either could sign as the other); allowed: one key per station (keel keygen)");
        }
      }
    }
    for (const auto& prev : keys) {
      if (prev.id == k.id) t.error("id", "station " + std::to_string(k.id) + " is listed twice");
    }
    if (keys.size() >= kernel::crew::kMaxStations) {
      t.error("id", "more than " + std::to_string(kernel::crew::kMaxStations) + " stations");
    }
    t.finish();
    keys.push_back(std::move(k));
  }
  if (keys.empty() && diag.ok()) {
    diag.error(path, root.line_of("station"), "station",
               "a key file with no [[station]] admits no console; allowed: at least one station (keel keygen PATH --station ID)");
  }
  root.finish();
  if (!diag.ok()) {
    error = diag.text();
    return false;
  }
  out = std::move(keys);
  return true;
}

bool write_key_file(const std::string& path, const std::vector<kernel::crew::StationKey>& stations, std::string& error) {
  // What the loader would refuse is never written (issue 15 item 13).
  if (stations.empty()) {
    error = path + ": a key file with no station admits no console; give at least one --station ID";
    return false;
  }
  for (size_t i = 0; i < stations.size(); ++i) {
    const auto& s = stations[i];
    if (weak_key(s.key)) {
      error = "station " + std::to_string(s.id) + ": a weak key (every byte the same) is never written";
      return false;
    }
    for (size_t j = 0; j < i; ++j) {
      if (stations[j].id == s.id) {
        error = "station " + std::to_string(s.id) + " is listed twice";
        return false;
      }
      if (stations[j].key == s.key) {
        error = "stations " + std::to_string(stations[j].id) + " and " + std::to_string(s.id) + " share a key";
        return false;
      }
    }
  }
  for (const auto& s : stations) {
    if (s.name.find_first_of("\"\\\n\r") != std::string::npos) {
      error = "station " + std::to_string(s.id) + ": name must not contain quotes, backslashes or newlines";
      return false;
    }
  }
  const std::string tmp = path + ".tmp";
  const mode_t old = ::umask(077);
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) {
      ::umask(old);
      error = tmp + ": cannot create";
      return false;
    }
    f << "# Keel crew keys: one AES-128-CMAC key per station (kernel/crew/README.md).\n"
         "# Secret: keep this file owner-only (chmod 600) and out of every repository.\n"
         "format = \"keel-crew-keys-1\"\n";
    for (const auto& s : stations) {
      f << "\n[[station]]\nid = " << static_cast<unsigned>(s.id) << "\nname = \"" << s.name
        << "\"\nkey = \"" << kernel::crew::key_hex(s.key) << "\"\n";
    }
    f.close();
    if (!f) {
      ::umask(old);
      error = tmp + ": write failed";
      return false;
    }
  }
  ::umask(old);
  if (::chmod(tmp.c_str(), 0600) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = path + ": cannot install the key file";
    return false;
  }
  return true;
}

}  // namespace keel::config
