// libFuzzer target: `keel import-uuvmodel`'s importer (config/uuvmodel_import.cpp), as
// cmd_import_uuvmodel runs it: a legacy UUVmodel.H text parsed and evaluated, and when it
// has no problem, written out as a Keel vehicle file, which the vehicle loader then reads.
// Input: u8 branch (bit 0: SI), then the .H text.
// Invariants: every diagnostic names the file ("fuzz.H:LINE: ..."); the vehicle file
// written is valid TOML; no sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/uuvmodel_import.hpp"
#include "config/vehicle_loader.hpp"

namespace {

void check_named(const keel::config::Diagnostics& diag, const std::string& file) {
  for (const std::string& line : diag.lines()) {
    if (line.compare(0, file.size() + 1, file + ":") != 0) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace keel::config;
  if (size < 1) return 0;
  const UuvBranch branch = (data[0] & 1) != 0 ? UuvBranch::kSi : UuvBranch::kBritish;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  Diagnostics diag;
  const UuvModel model = parse_uuvmodel(text, "fuzz.H", branch, diag);
  check_named(diag, "fuzz.H");
  if (!diag.ok()) return 0;
  const std::string toml = uuvmodel_to_vehicle_toml(model, "fuzz", "fuzz.H", branch, diag);
  check_named(diag, "fuzz.H");
  if (!diag.ok()) return 0;
  Diagnostics parsed;
  if (!Document::parse_text(toml, "fuzz.toml", parsed) || !parsed.ok()) __builtin_trap();
  Diagnostics loaded;
  (void)load_vehicle(toml, "fuzz.toml", loaded);
  check_named(loaded, "fuzz.toml");
  return 0;
}
