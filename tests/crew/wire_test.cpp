// Crew wire v1, kOrder v1, kClaim v1, kFault v1: round trips, authentication of wire
// messages end to end, and refusal of malformed bytes.
#include <CppUTest/TestHarness.h>

#include "kernel/crew/wire.hpp"
#include "tests/crew/crew_test_support.hpp"

using namespace keel::kernel;
using namespace keel::kernel::crew;

TEST_GROUP(CrewWire) {
  std::vector<StationKey> keys;
  Authenticator auth;
  Signer signer;
  std::string err;
  std::array<uint8_t, kWireMaxBytes> buf{};
  void setup() override {
    keys = test_keys({4});
    CHECK_TRUE(auth.configure(keys, false, err));
    CHECK_TRUE(signer.configure(4, keys[0].key, err));
  }
  CrewMessage control() {
    CrewMessage m;
    m.type = MessageType::kControl;
    m.station = 4;
    m.role = static_cast<uint8_t>(Role::kHelmsman);
    m.counter = signer.next_counter();
    m.count = 2;
    m.fields[0] = {Field::kRudderDeg, -10.5};
    m.fields[1] = {Field::kEot, 3};
    return m;
  }
  AuthResult verify(std::span<const uint8_t> bytes, CrewMessage& out) {
    std::span<const uint8_t> a, mac;
    CHECK(decode_wire(bytes, out, a, mac) == DecodeResult::kOk);
    return auth.verify_full({out.station, out.role, wire_data_id(out.type), out.counter}, a, mac);
  }
};

TEST(CrewWire, ControlRoundTripsAndVerifies) {
  const auto m = control();
  const size_t n = encode_wire(m, signer, buf);
  LONGS_EQUAL(kWireHeaderBytes + 18 + 1 + kMacBytes, n);
  CrewMessage d;
  CHECK(verify(std::span<const uint8_t>(buf.data(), n), d) == AuthResult::kOk);
  LONGS_EQUAL(4, d.station);
  LONGS_EQUAL(0, d.role);
  UNSIGNED_LONGS_EQUAL(1, d.counter);
  LONGS_EQUAL(2, d.count);
  CHECK(d.fields[0].field == Field::kRudderDeg);
  DOUBLES_EQUAL(-10.5, d.fields[0].value, 0);
  DOUBLES_EQUAL(3, d.fields[1].value, 0);
}

TEST(CrewWire, TamperedByteFailsTheMac) {
  const size_t n = encode_wire(control(), signer, buf);
  for (size_t i : {size_t{2}, size_t{3}, size_t{5}, size_t{14}, size_t{20}}) {
    auto copy = buf;
    copy[i] ^= 0x04;
    CrewMessage d;
    std::span<const uint8_t> a, mac;
    if (decode_wire(std::span<const uint8_t>(copy.data(), n), d, a, mac) != DecodeResult::kOk) continue;
    const auto r = auth.verify_full({d.station, d.role, wire_data_id(d.type), d.counter}, a, mac);
    CHECK_TEXT(r == AuthResult::kBadMac || r == AuthResult::kUnknownStation, std::to_string(i).c_str());
  }
}

TEST(CrewWire, ClaimReleaseAssignHeartbeatRoundTrip) {
  for (auto t : {MessageType::kClaim, MessageType::kRelease, MessageType::kAssign, MessageType::kHeartbeat}) {
    CrewMessage m;
    m.type = t;
    m.station = 4;
    m.counter = signer.next_counter();
    if (t != MessageType::kHeartbeat) {
      m.roles.add(Role::kHelmsman);
      m.roles.add(Role::kWeapons);
    }
    m.target = 9;
    const size_t n = encode_wire(m, signer, buf);
    CHECK(n > 0);
    CrewMessage d;
    CHECK(verify(std::span<const uint8_t>(buf.data(), n), d) == AuthResult::kOk);
    CHECK(d.type == t);
    if (t != MessageType::kHeartbeat) CHECK(d.roles == m.roles);
    if (t == MessageType::kAssign) LONGS_EQUAL(9, d.target);
  }
}

TEST(CrewWire, MalformedBytesRefused) {
  const size_t n = encode_wire(control(), signer, buf);
  CrewMessage d;
  std::span<const uint8_t> a, mac;
  CHECK(decode_wire(std::span<const uint8_t>(buf.data(), n - 1), d, a, mac) == DecodeResult::kMalformed);
  CHECK(decode_wire(std::span<const uint8_t>(buf.data(), 5), d, a, mac) == DecodeResult::kMalformed);
  auto copy = buf;
  copy[0] = 2;  // version
  CHECK(decode_wire(std::span<const uint8_t>(copy.data(), n), d, a, mac) == DecodeResult::kMalformed);
  copy = buf;
  copy[13] = static_cast<uint8_t>(kFieldCount);  // unknown field id
  CHECK(decode_wire(std::span<const uint8_t>(copy.data(), n), d, a, mac) == DecodeResult::kMalformed);
  copy = buf;
  copy[12] = 3;  // count says more fields than present
  CHECK(decode_wire(std::span<const uint8_t>(copy.data(), n), d, a, mac) == DecodeResult::kMalformed);
  copy = buf;
  copy[1] = 9;  // type
  CHECK(decode_wire(std::span<const uint8_t>(copy.data(), n), d, a, mac) == DecodeResult::kMalformed);
}

TEST(CrewWire, OrderClaimFaultRoundTrip) {
  CrewMessage m = control();
  m.station = 0;
  std::array<uint8_t, 512> b{};
  size_t n = encode_order(m, b);
  LONGS_EQUAL(4 + 18, n);
  CrewMessage d;
  CHECK(decode_order(std::span<const uint8_t>(b.data(), n), d) == DecodeResult::kOk);
  LONGS_EQUAL(2, d.count);
  DOUBLES_EQUAL(-10.5, d.fields[0].value, 0);
  CHECK(decode_order(std::span<const uint8_t>(b.data(), n - 1), d) == DecodeResult::kMalformed);

  CrewMessage c;
  c.type = MessageType::kAssign;
  c.station = 0;
  c.roles.add(Role::kOod);
  c.target = 3;
  n = encode_claim(c, b);
  CHECK(decode_claim(std::span<const uint8_t>(b.data(), n), d) == DecodeResult::kOk);
  CHECK(d.type == MessageType::kAssign);
  CHECK(d.roles.has(Role::kOod));
  LONGS_EQUAL(3, d.target);
  b[4] = 7;  // no such role
  CHECK(decode_claim(std::span<const uint8_t>(b.data(), n), d) == DecodeResult::kMalformed);

  Fault f{FaultType::kSilenceStation, 5}, g;
  n = encode_fault(f, b);
  CHECK(decode_fault(std::span<const uint8_t>(b.data(), n), g) == DecodeResult::kOk);
  LONGS_EQUAL(5, g.station);
  CHECK(g.type == FaultType::kSilenceStation);
  n = encode_fault(Fault{FaultType::kNonFiniteState, 0}, b);
  CHECK(decode_fault(std::span<const uint8_t>(b.data(), n), g) == DecodeResult::kOk);
  CHECK(g.type == FaultType::kNonFiniteState);
  b[1] = 3;  // no such fault
  CHECK(decode_fault(std::span<const uint8_t>(b.data(), n), g) == DecodeResult::kMalformed);
}
