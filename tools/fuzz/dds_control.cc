// libFuzzer target: the DDS ControlInput path, from a received sample to the crew arbiter:
// net/dds/samples.cpp wire_of (the bridge's I/O thread: sample fields -> crew wire v1
// bytes, oversized fields -> kMalformedWire), net/dds/control_wire.cpp split_wire and
// assemble_wire (the panel's side), then the bytes as a kControlInput input decoded,
// authenticated and arbitrated in the kernel thread (kernel/crew/wire.cpp, arbiter.cpp).
// The input is a sequence of records:
//   u8 op, then the sample's fields as the IDL lays them out: u8 version, u8 type,
//   u8 station, u8 role, u64 counter (LE), u16 payload_size (LE, may exceed the bound),
//   min(payload_size, 240) payload bytes, u8 mac_size, min(mac_size, 32) MAC bytes.
//   op & 0x80: the target signs the message as its station would (a 16-byte MAC over the
//     authenticated bytes, with the station's key), so the fuzzer reaches the arbiter.
//   op & 0x07: ticks to run after the record.
// Invariants: wire_of stays within kControlWireMax; bytes split_wire accepts reassemble
// identically; no allocation in a tick; no sanitizer report.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "kernel/crew/wire.hpp"
#include "net/dds/control_wire.hpp"
#include "net/dds/samples.hpp"
#include "tools/fuzz/crew_rig.hpp"

namespace {
using namespace keel;
namespace crew = keel::kernel::crew;
namespace dds = keel::net::dds;

void sign(fuzz::CrewRig& rig, std::span<uint8_t> wire) {
  crew::CrewMessage m;
  std::span<const uint8_t> authenticated, mac;
  if (crew::decode_wire(wire, m, authenticated, mac) != crew::DecodeResult::kOk) return;
  if (m.station < 1 || m.station > fuzz::kStations || mac.size() != crew::kMacBytes) return;
  crew::MacTag tag{};
  if (!rig.signers[m.station].mac_full(m.role, crew::wire_data_id(m.type), m.counter, authenticated, tag)) {
    __builtin_trap();
  }
  std::memcpy(wire.data() + (mac.data() - wire.data()), tag.data(), tag.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::CrewRig& rig = fuzz::CrewRig::fresh();
  fuzz::Bytes in({data, size});
  int records = 0;
  while (!in.empty() && records++ < 256) {
    const uint8_t op = in.u8();
    dds::ControlInputMsg msg;
    std::memset(&msg, 0, sizeof msg);
    msg.version = in.u8();
    msg.type = in.u8();
    msg.station = in.u8();
    msg.role = in.u8();
    msg.counter = in.u64();
    msg.payload_size = static_cast<uint16_t>(in.u8() | in.u8() << 8);
    const std::span<const uint8_t> p = in.take(std::min<size_t>(msg.payload_size, sizeof msg.payload));
    std::memcpy(msg.payload, p.data(), p.size());
    msg.mac_size = in.u8();
    const std::span<const uint8_t> m = in.take(std::min<size_t>(msg.mac_size, sizeof msg.mac));
    std::memcpy(msg.mac, m.data(), m.size());

    std::array<uint8_t, dds::kControlWireMax> wire{};
    const size_t n = dds::wire_of(msg, wire);
    if (n == 0 || n > dds::kControlWireMax) __builtin_trap();
    dds::ControlInputFields f;
    if (dds::split_wire({wire.data(), n}, f) == Status::kOk) {
      std::array<uint8_t, dds::kControlWireMax> again{};
      const size_t k = dds::assemble_wire(f, again);
      if (k != n || std::memcmp(again.data(), wire.data(), n) != 0) __builtin_trap();
    }
    if ((op & 0x80) != 0) sign(rig, {wire.data(), n});
    rig.src.add(kernel::InputKind::kControlInput, {wire.data(), n});
    for (int t = 0; t < (op & 0x07); ++t) rig.tick();
  }
  rig.tick();
  return 0;
}
