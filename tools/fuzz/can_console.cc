// libFuzzer target: console CAN frames through CanConsoles and the crew arbiter, with
// authentication (panels_can/consoles.cpp, kernel/crew/auth.cpp, hal::from_wire).
// The input is a sequence of records, each starting with an op byte:
//   op & 0x80 set: a console frame the target signs as its station would, so the fuzzer
//     reaches the range checks and the arbiter behind the MAC:
//       u8 message (index into the catalogue, modulo its size), u8 station (low 4 bits),
//       u8 counter step, then the message's dlc payload bytes (freshness and MAC are
//       overwritten by the signature)
//   else: u8 n, then n raw kCanFrame wire bytes, handed to the kernel as they are
//   op & 0x07: ticks to run after the record (0..7)
// Invariants: no sanitizer report, no allocation in a tick.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "panels_can/codec.hpp"
#include "panels_can/console_frames.hpp"
#include "panels_can/keel_consoles.hpp"
#include "tools/fuzz/crew_rig.hpp"

namespace {
using namespace keel;
namespace crew = keel::kernel::crew;

// A signed console frame from raw payload bytes (ConsoleFrameBuilder::seal's layout).
hal::CanFrame signed_frame(fuzz::CrewRig& rig, fuzz::Bytes& in) {
  const panels_can::MessageDef& m = panels_can::dbc::kMessages[in.u8() % panels_can::dbc::kMessages.size()];
  const uint8_t station = in.u8() & panels_can::kStationMask;
  const uint8_t step = in.u8();
  hal::CanFrame f;
  f.id = m.station_in_id ? (m.id | station) : m.id;
  f.len = m.dlc;
  if (m.fd) f.flags = hal::kCanFd | hal::kCanBrs;
  const std::span<const uint8_t> raw = in.take(m.dlc);
  for (size_t i = 0; i < raw.size(); ++i) f.data[i] = raw[i];
  if (station < 1 || station > fuzz::kStations || m.auth != panels_can::AuthKind::kClassic ||
      m.freshness_index < 0 || m.mac_index < 0) {
    return f;  // unsignable: goes in as it is
  }
  crew::Signer& s = rig.signers[station];
  s.set_counter(s.counter() + (step == 0 ? 1 : step));
  const crew::ClassicLayout layout = panels_can::classic_layout(m);
  std::array<uint8_t, crew::kMacBytes> mac{};
  uint64_t fresh = 0;
  const std::span<uint8_t> data{f.data.data(), f.len};
  if (!s.mac_classic(m.role, f.id, s.counter(), layout, data.first(m.auth_payload_bytes), fresh,
                     {mac.data(), crew::mac_bytes(layout)})) {
    __builtin_trap();
  }
  const panels_can::SignalDef& fs = m.signals[static_cast<size_t>(m.freshness_index)];
  const uint64_t fmask = fs.length >= 64 ? ~uint64_t{0} : (uint64_t{1} << fs.length) - 1;
  panels_can::set_raw(data, fs, fresh & fmask);
  const panels_can::SignalDef& ms = m.signals[static_cast<size_t>(m.mac_index)];
  const size_t first = ms.start_bit / 8;
  for (size_t i = 0; i < ms.length / 8 && i < crew::mac_bytes(layout) && first + i < f.len; ++i) {
    f.data[first + i] = mac[i];
  }
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::CrewRig& rig = fuzz::CrewRig::fresh();
  fuzz::Bytes in({data, size});
  int records = 0;
  while (!in.empty() && records++ < 512) {
    const uint8_t op = in.u8();
    if ((op & 0x80) != 0) {
      const hal::CanFrame f = signed_frame(rig, in);
      std::array<uint8_t, hal::kCanWireMax> w{};
      const size_t n = hal::to_wire(f, w);
      rig.src.add(kernel::InputKind::kCanFrame, {w.data(), n});
    } else {
      rig.src.add(kernel::InputKind::kCanFrame, in.take(in.u8()));
    }
    for (int t = 0; t < (op & 0x07); ++t) rig.tick();
  }
  rig.tick();
  return 0;
}
