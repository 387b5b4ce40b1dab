// libFuzzer target: the candump log reader behind `--can-replay` and keel-cantool
// (hal/can/candump.cpp), one log per input, read line by line as read_candump_file does.
// Invariants: a refused line says why; an accepted line holds a valid frame, and writing
// it back (format_candump_line, format_cansend) reads back to the same frame, time and
// interface (format_cansend without kCanBridged: cansend has no marker); no sanitizer report.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hal/can/candump.hpp"

namespace {
using namespace keel::hal;

bool same(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len || a.flags != b.flags) return false;
  for (size_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

void one_line(std::string_view line) {
  std::string err;
  const auto r = parse_candump_line(line, err);
  if (!r) {
    if (err.empty()) __builtin_trap();
    return;
  }
  if (!valid(r->frame)) __builtin_trap();
  std::array<char, kCandumpLineMax + 64> buf{};
  const size_t n = format_candump_line(r->t_ns, r->iface, r->frame, buf);
  if (n == 0 && r->iface.size() < 16) __builtin_trap();
  if (n > 0) {
    std::string_view text(buf.data(), n);
    while (!text.empty() && (text.back() == '\n')) text.remove_suffix(1);
    const auto back = parse_candump_line(text, err);
    if (!back || back->t_ns != r->t_ns || back->iface != r->iface || !same(back->frame, r->frame)) __builtin_trap();
  }
  const size_t k = format_cansend(r->frame, buf);
  if (k == 0) __builtin_trap();
  CanFrame f;
  CanFrame local = r->frame;  // cansend syntax has no bridged marker
  local.flags = static_cast<uint8_t>(local.flags & ~kCanBridged);
  if (!parse_cansend({buf.data(), k}, f, err) || !same(f, local)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  while (!text.empty()) {
    const size_t eol = text.find('\n');
    one_line(text.substr(0, eol));
    if (eol == std::string_view::npos) break;
    text.remove_prefix(eol + 1);
  }
  return 0;
}
