// libFuzzer target: the cannelloni datagram decoder (hal/can/cannelloni_port.cpp), one
// datagram per input, as CannelloniPort's receive thread decodes it.
// Invariants: every decoded frame is valid (hal::valid) and survives the kCanFrame wire
// form unchanged; the decoded frames re-encode into a datagram that decodes to the same
// frames and sequence number; no sanitizer report.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/can/cannelloni_port.hpp"

namespace {
using namespace keel::hal;

bool same(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len || a.flags != b.flags) return false;
  for (size_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

std::array<CanFrame, 512> g_frames;
std::array<CanFrame, 512> g_again;
std::array<uint8_t, 64 * 1024> g_dgram;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const CannelloniDecode d = cannelloni_decode({data, size}, g_frames);
  if (d.frames > g_frames.size()) __builtin_trap();
  for (size_t i = 0; i < d.frames; ++i) {
    const CanFrame& f = g_frames[i];
    if (!valid(f)) __builtin_trap();
    std::array<uint8_t, kCanWireMax> w{};
    const size_t n = to_wire(f, w);
    CanFrame back;
    if (n == 0 || from_wire({w.data(), n}, back) != WireError::kOk || !same(f, back)) __builtin_trap();
  }
  if (d.frames == 0) return 0;
  size_t used = 0;
  const size_t n = cannelloni_encode({g_frames.data(), d.frames}, d.seq, g_dgram, used);
  if (n == 0 || used == 0 || used > d.frames) __builtin_trap();
  const CannelloniDecode e = cannelloni_decode({g_dgram.data(), n}, g_again);
  if (!e.ok || e.seq != d.seq || e.frames != used) __builtin_trap();
  for (size_t i = 0; i < used; ++i) {
    if (!same(g_frames[i], g_again[i])) __builtin_trap();
  }
  return 0;
}
