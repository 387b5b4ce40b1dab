// DIS codec: byte-exact known PDU, round trips in DIS 6 and 7, zero pads, header lengths,
// refusals by reason, and the captured vectors.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "net/dis/pdu.hpp"
#include "tests/net/tshark_support.hpp"

// CppUTest last: its new/delete macros must not reach the standard headers.
#include <CppUTest/TestHarness.h>

using namespace keel::net::dis;
using keel::test::Bytes;

namespace {

Bytes hex(const char* s) {
  Bytes out;
  int hi = -1;
  for (; *s; ++s) {
    int v;
    if (*s >= '0' && *s <= '9') v = *s - '0';
    else if (*s >= 'a' && *s <= 'f') v = *s - 'a' + 10;
    else continue;
    if (hi < 0) {
      hi = v;
    } else {
      out.push_back(static_cast<uint8_t>(hi * 16 + v));
      hi = -1;
    }
  }
  return out;
}

// The hand-made DIS 7 ES PDU of ../shared/reference/dis.md §1.10 (decoded by tshark, KDIS,
// open-dis-cpp and open-dis-python alike).
const char* kReferenceEs =
    "07 01 01 01 57c962fd 0090 00 00"
    "0001 0c1d 002a 01 00"
    "01 04 00e1 03 05 01 00  01 04 00e1 03 05 01 00"
    "3fc00000 c0100000 00000000"
    "41342ad13c2887c2 c152d0f9614e5499 414d0e68267f5961"
    "3f000000 bdcccccd 3d4ccccd"
    "00000000"
    "04 000000000000000000000000000000 3c23d70a 3ca3d70a 00000000 00000000 00000000 3a83126f"
    "01 53534e373734 0000000000 00000000";

EntityState reference_es() {
  EntityState p;
  p.header.version = 7;
  p.header.exercise = 1;
  p.header.timestamp = timestamp_from_ns(1'234'500'000'000, true);
  p.id = {1, 3101, 42};
  p.force_id = 1;
  p.type = {1, 4, 225, 3, 5, 1, 0};
  p.alt_type = p.type;
  p.velocity_mps = {1.5f, -2.25f, 0.0f};
  p.location_m = {1321681.2349934434, -4932581.520405912, 3808464.300761387};
  p.orientation = {0.5f, -0.1f, 0.05f};
  p.dr.algorithm = 4;
  p.dr.accel_mps2 = {0.01f, 0.02f, 0.0f};
  p.dr.ang_vel_rps = {0.0f, 0.0f, 0.001f};
  p.marking.set("SSN774");
  return p;
}

std::string dump(const uint8_t* p, size_t n) {
  std::string s;
  char b[4];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    s += b;
  }
  return s;
}

uint16_t be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }

}  // namespace

TEST_GROUP(DisCodec){};

TEST(DisCodec, TimestampMatchesThePublishedValue) {
  // 1234.5 s past the hour, absolute: 0x57c962fd (reference §1.3, tshark "20:34.500000").
  UNSIGNED_LONGS_EQUAL(0x57c962fdu, timestamp_from_ns(1'234'500'000'000, true));
  UNSIGNED_LONGS_EQUAL(0x57c962fcu, timestamp_from_ns(1'234'500'000'000 + 3'600'000'000'000, false));
  DOUBLES_EQUAL(1234.5, timestamp_seconds_past_hour(0x57c962fdu), 2e-6);
  UNSIGNED_LONGS_EQUAL(0u, timestamp_from_ns(0, false));
}

TEST(DisCodec, EntityStateEncodesTheReferencePduByteForByte) {
  const Bytes want = hex(kReferenceEs);
  UNSIGNED_LONGS_EQUAL(144, want.size());
  std::array<uint8_t, 256> out{};
  const size_t n = encode(reference_es(), out);
  UNSIGNED_LONGS_EQUAL(144, n);
  STRCMP_EQUAL(dump(want.data(), want.size()).c_str(), dump(out.data(), n).c_str());
}

TEST(DisCodec, EntityStateRoundTripsWithParameters) {
  EntityState p = reference_es();
  std::array<uint8_t, 32> params{};
  for (size_t i = 0; i < params.size(); ++i) params[i] = static_cast<uint8_t>(i + 1);
  p.param_count = 2;
  p.params = params;
  p.appearance = 0x00401200;
  p.capabilities = 0x5;
  std::array<uint8_t, 512> out{};
  const size_t n = encode(p, out);
  UNSIGNED_LONGS_EQUAL(176, n);
  UNSIGNED_LONGS_EQUAL(176, be16(&out[8]));
  EntityState d;
  LONGS_EQUAL(static_cast<int>(Error::kOk), static_cast<int>(decode(std::span<const uint8_t>(out.data(), n), d)));
  CHECK(d.id == p.id);
  CHECK(d.type == p.type);
  DOUBLES_EQUAL(p.location_m.x, d.location_m.x, 0);
  DOUBLES_EQUAL(p.location_m.z, d.location_m.z, 0);
  DOUBLES_EQUAL(p.orientation.theta, d.orientation.theta, 0);
  UNSIGNED_LONGS_EQUAL(p.appearance, d.appearance);
  UNSIGNED_LONGS_EQUAL(p.capabilities, d.capabilities);
  UNSIGNED_LONGS_EQUAL(4, d.dr.algorithm);
  STRCMP_EQUAL("SSN774", std::string(d.marking.view()).c_str());
  UNSIGNED_LONGS_EQUAL(2, d.param_count);
  MEMCMP_EQUAL(params.data(), d.params.data(), 32);
}

TEST(DisCodec, Dis6HeaderHasZeroPaddingWhereDis7HasStatus) {
  EntityState p = reference_es();
  p.header.version = 6;
  p.header.status = 0xFF;  // must not reach the wire in DIS 6
  std::array<uint8_t, 256> out{};
  out.fill(0xAA);
  const size_t n = encode(p, out);
  UNSIGNED_LONGS_EQUAL(144, n);
  UNSIGNED_LONGS_EQUAL(6, out[0]);
  UNSIGNED_LONGS_EQUAL(0, out[10]);
  UNSIGNED_LONGS_EQUAL(0, out[11]);
  p.header.version = 7;
  p.header.status = 0x02;
  (void)encode(p, out);
  UNSIGNED_LONGS_EQUAL(0x02, out[10]);
  UNSIGNED_LONGS_EQUAL(0, out[11]);
}

TEST(DisCodec, MarkingIsNulPaddedEvenWithGarbageAfterTheNul) {
  EntityState p = reference_es();
  p.marking.chars = {'A', 'B', '\0', 'x', 'y', 'z', 'q', 'q', 'q', 'q', 'q'};
  std::array<uint8_t, 256> out{};
  out.fill(0xAA);
  CHECK(encode(p, out) == 144);
  for (size_t i = 131; i < 140; ++i) UNSIGNED_LONGS_EQUAL(0, out[i]);
  UNSIGNED_LONGS_EQUAL('A', out[129]);
}

TEST(DisCodec, FireAndDetonationRoundTripWithZeroPads) {
  for (uint8_t version : {uint8_t{6}, uint8_t{7}}) {
    Fire f;
    f.header.version = version;
    f.header.exercise = 3;
    f.firing = {1, 3101, 42};
    f.target = {2, 7, 9};
    f.munition = {1, 3101, 43};
    f.event = {1, 3101, 17};
    f.fire_mission = 5;
    f.location_m = {1.0e6, -4.9e6, 3.8e6};
    f.descriptor = {{2, 7, 225, 1, 10, 1, 0}, 1000, 1000, 1, 0};
    f.velocity_mps = {1.0f, 2.0f, -3.0f};
    f.range_m = 12000.0f;
    std::array<uint8_t, 128> out{};
    out.fill(0xAA);
    const size_t n = encode(f, out);
    UNSIGNED_LONGS_EQUAL(96, n);
    UNSIGNED_LONGS_EQUAL(96, be16(&out[8]));
    Fire fd;
    LONGS_EQUAL(0, static_cast<int>(decode(std::span<const uint8_t>(out.data(), n), fd)));
    CHECK(fd.event == f.event);
    CHECK(fd.descriptor.munition == f.descriptor.munition);
    UNSIGNED_LONGS_EQUAL(1000, fd.descriptor.warhead);
    DOUBLES_EQUAL(12000.0, fd.range_m, 0);

    Detonation d;
    d.header.version = version;
    d.firing = f.firing;
    d.target = f.target;
    d.munition = f.munition;
    d.event = f.event;
    d.velocity_mps = {0.5f, 0.25f, 0.0f};
    d.location_m = {1.0e6, -4.9e6, 3.8e6};
    d.descriptor = f.descriptor;
    d.descriptor.fuse = 3000;
    d.location_entity_m = {10.0f, -1.0f, 2.0f};
    d.result = static_cast<uint8_t>(DetonationResult::kEntityProximate);
    out.fill(0xAA);
    const size_t m = encode(d, out);
    UNSIGNED_LONGS_EQUAL(104, m);
    UNSIGNED_LONGS_EQUAL(0, out[102]);
    UNSIGNED_LONGS_EQUAL(0, out[103]);
    Detonation dd;
    LONGS_EQUAL(0, static_cast<int>(decode(std::span<const uint8_t>(out.data(), m), dd)));
    UNSIGNED_LONGS_EQUAL(2, dd.result);
    UNSIGNED_LONGS_EQUAL(3000, dd.descriptor.fuse);
    CHECK(dd.event == f.event);
  }
}

TEST(DisCodec, SimulationManagementRoundTrips) {
  std::array<uint8_t, 64> out{};
  StopFreeze s;
  s.originating = {9, 9, 0};
  s.receiving = {kAllSites, kAllApplications, 0};
  s.reason = 1;
  s.frozen_behavior = 0x02;
  s.request_id = 77;
  out.fill(0xAA);
  size_t n = encode(s, out);
  UNSIGNED_LONGS_EQUAL(40, n);
  UNSIGNED_LONGS_EQUAL(0, out[34]);
  UNSIGNED_LONGS_EQUAL(0, out[35]);
  StopFreeze sd;
  LONGS_EQUAL(0, static_cast<int>(decode(std::span<const uint8_t>(out.data(), n), sd)));
  UNSIGNED_LONGS_EQUAL(77, sd.request_id);
  UNSIGNED_LONGS_EQUAL(2, sd.frozen_behavior);

  StartResume r;
  r.request_id = 78;
  r.simulation_time = {1, 1000};
  n = encode(r, out);
  UNSIGNED_LONGS_EQUAL(44, n);
  StartResume rd;
  LONGS_EQUAL(0, static_cast<int>(decode(std::span<const uint8_t>(out.data(), n), rd)));
  UNSIGNED_LONGS_EQUAL(78, rd.request_id);
  UNSIGNED_LONGS_EQUAL(1000, rd.simulation_time.time_past_hour);

  Acknowledge a;
  a.ack_flag = static_cast<uint16_t>(AckFlag::kStopFreeze);
  a.response_flag = static_cast<uint16_t>(ResponseFlag::kAbleToComply);
  a.request_id = 77;
  n = encode(a, out);
  UNSIGNED_LONGS_EQUAL(32, n);
  Acknowledge ad;
  LONGS_EQUAL(0, static_cast<int>(decode(std::span<const uint8_t>(out.data(), n), ad)));
  UNSIGNED_LONGS_EQUAL(4, ad.ack_flag);
}

TEST(DisCodec, EncoderRefusesTooSmallBuffersAndInconsistentCounts) {
  std::array<uint8_t, 143> small{};
  UNSIGNED_LONGS_EQUAL(0, encode(reference_es(), small));
  EntityState p = reference_es();
  p.param_count = 1;  // but no bytes
  std::array<uint8_t, 256> out{};
  UNSIGNED_LONGS_EQUAL(0, encode(p, out));
}

// ---- refusals --------------------------------------------------------------------------

namespace {
Error decode_bytes(const Bytes& b) {
  AnyPdu any;
  Error last = Error::kOk;
  decode_datagram(b, any, [&](Error e, const AnyPdu&, std::span<const uint8_t>) {
    if (e != Error::kOk) last = e;
  });
  return last;
}
Bytes reference_bytes() { return hex(kReferenceEs); }
}  // namespace

TEST(DisCodec, RefusesTruncatedPdus) {
  Bytes b = reference_bytes();
  b.resize(100);  // header says 144
  LONGS_EQUAL(static_cast<int>(Error::kTruncated), static_cast<int>(decode_bytes(b)));
  b.resize(5);
  LONGS_EQUAL(static_cast<int>(Error::kTruncated), static_cast<int>(decode_bytes(b)));
  b.clear();
  LONGS_EQUAL(static_cast<int>(Error::kTruncated), static_cast<int>(decode_bytes(b)));
  // Header length consistent but shorter than the ES fixed part.
  b = reference_bytes();
  b.resize(120);
  b[8] = 0;
  b[9] = 120;
  LONGS_EQUAL(static_cast<int>(Error::kTruncated), static_cast<int>(decode_bytes(b)));
}

TEST(DisCodec, RefusesHeaderLengthThatDisagreesWithTheDatagram) {
  Bytes b = reference_bytes();
  b.push_back(0);  // one trailing byte after a complete PDU
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(decode_bytes(b)));
  b = reference_bytes();
  b[8] = 0;
  b[9] = 0;  // zero length (open-dis-java issue #68)
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(decode_bytes(b)));
  b = reference_bytes();
  b.resize(160, 0);  // header and datagram say 160, but N = 0 means 144
  b[9] = 160;
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(decode_bytes(b)));
}

TEST(DisCodec, RefusesCountsThatOverrunThePdu) {
  Bytes b = reference_bytes();
  b[19] = 3;  // three variable parameters claimed, none present
  LONGS_EQUAL(static_cast<int>(Error::kCountOverrun), static_cast<int>(decode_bytes(b)));
  auto sd = keel::test::read_bytes("tests/net/vectors/SetDataPdu-vbs-script-cmd.raw");
  CHECK(sd.has_value());
  Bytes s = *sd;
  s[39] = 2;  // two variable datums claimed, one present
  LONGS_EQUAL(static_cast<int>(Error::kCountOverrun), static_cast<int>(decode_bytes(s)));
  s = *sd;
  s[44] = 0x10;  // datum length in bits far past the PDU
  LONGS_EQUAL(static_cast<int>(Error::kCountOverrun), static_cast<int>(decode_bytes(s)));
  s = *sd;
  s[35] = 0xFF;  // 255 fixed datums
  LONGS_EQUAL(static_cast<int>(Error::kCountOverrun), static_cast<int>(decode_bytes(s)));
}

TEST(DisCodec, RefusesUnknownVersionsAndNonFiniteValues) {
  for (uint8_t v : {uint8_t{0}, uint8_t{4}, uint8_t{8}, uint8_t{255}}) {
    Bytes b = reference_bytes();
    b[0] = v;
    LONGS_EQUAL(static_cast<int>(Error::kUnknownVersion), static_cast<int>(decode_bytes(b)));
  }
  Bytes b = reference_bytes();
  b[48] = 0x7f;  // location x = NaN
  b[49] = 0xf8;
  LONGS_EQUAL(static_cast<int>(Error::kNonFinite), static_cast<int>(decode_bytes(b)));
}

TEST(DisCodec, BundledPdusAreSplitByTheirHeaderLengths) {
  Bytes b = reference_bytes();
  Bytes two = b;
  two.insert(two.end(), b.begin(), b.end());
  AnyPdu any;
  int ok = 0, bad = 0;
  decode_datagram(two, any, [&](Error e, const AnyPdu& p, std::span<const uint8_t> bytes) {
    if (e == Error::kOk && p.entity_state.id.entity == 42 && bytes.size() == 144) ++ok;
    else ++bad;
  });
  LONGS_EQUAL(2, ok);
  LONGS_EQUAL(0, bad);
}

TEST(DisCodec, UnsupportedTypesAreReportedNotRefused) {
  Bytes b = reference_bytes();
  b[2] = 26;  // Signal
  LONGS_EQUAL(static_cast<int>(Error::kUnsupported), static_cast<int>(decode_bytes(b)));
  STRCMP_EQUAL("", std::string(reason_name(Error::kUnsupported)).c_str());
  STRCMP_EQUAL("dis.truncated", std::string(reason_name(Error::kTruncated)).c_str());
}

// ---- captured vectors, judged against tshark ----------------------------------------------

TEST(DisCodec, CapturedEntityStateDecodesToWhatTsharkReports) {
  auto raw = keel::test::read_bytes("tests/net/vectors/EntityStatePdu-26.raw");
  CHECK(raw.has_value());
  AnyPdu any;
  CHECK(decode_one(*raw, any) == Error::kOk);
  const EntityState& e = any.entity_state;
  if (!keel::test::tshark_available()) FAIL("tshark/text2pcap not installed (tools/deps/debian-packages.txt)");
  std::string err;
  auto rows = keel::test::tshark_fields(
      {*raw},
      {"dis.proto_ver", "dis.exer_id", "dis.pdu_length", "dis.entity_id_site", "dis.entity_id_application",
       "dis.entity_id_entity", "dis.force_id", "dis.entityKind", "dis.entityDomain", "dis.country",
       "dis.entity_location.x", "dis.entity_location.y", "dis.entity_location.z", "dis.entity_orientation.psi",
       "dis.entity_orientation.theta", "dis.entity_orientation.phi", "dis.appearance", "dis.entity_marking",
       "dis.entity_marking_character_set", "dis.capabilities", "dis.entity_linear_velocity.x"},
      err);
  if (!rows) FAIL(err.c_str());
  auto& r = (*rows)[0];
  auto num = [&](const char* f, size_t i = 0) { return std::stod(r[f].at(i)); };
  LONGS_EQUAL(static_cast<long>(num("dis.proto_ver")), e.header.version);
  LONGS_EQUAL(static_cast<long>(num("dis.exer_id")), e.header.exercise);
  LONGS_EQUAL(static_cast<long>(num("dis.pdu_length")), e.header.length);
  LONGS_EQUAL(static_cast<long>(num("dis.entity_id_site")), e.id.site);
  LONGS_EQUAL(static_cast<long>(num("dis.entity_id_application")), e.id.application);
  LONGS_EQUAL(static_cast<long>(num("dis.entity_id_entity")), e.id.entity);
  LONGS_EQUAL(static_cast<long>(num("dis.force_id")), e.force_id);
  LONGS_EQUAL(static_cast<long>(num("dis.entityKind", 0)), e.type.kind);
  LONGS_EQUAL(static_cast<long>(num("dis.entityDomain", 0)), e.type.domain);
  LONGS_EQUAL(static_cast<long>(num("dis.country", 0)), e.type.country);
  LONGS_EQUAL(static_cast<long>(num("dis.entityKind", 1)), e.alt_type.kind);
  DOUBLES_EQUAL(num("dis.entity_location.x"), e.location_m.x, 1e-6);
  DOUBLES_EQUAL(num("dis.entity_location.y"), e.location_m.y, 1e-6);
  DOUBLES_EQUAL(num("dis.entity_location.z"), e.location_m.z, 1e-6);
  DOUBLES_EQUAL(num("dis.entity_orientation.psi"), e.orientation.psi, 1e-5);
  DOUBLES_EQUAL(num("dis.entity_orientation.theta"), e.orientation.theta, 1e-5);
  DOUBLES_EQUAL(num("dis.entity_orientation.phi"), e.orientation.phi, 1e-5);
  UNSIGNED_LONGS_EQUAL(std::stoul(r["dis.appearance"].at(0), nullptr, 16), e.appearance);
  STRCMP_EQUAL(r["dis.entity_marking"].at(0).c_str(), std::string(e.marking.view()).c_str());
  // tshark 4.0 labels the DR algorithm with the marking character set's field name.
  LONGS_EQUAL(static_cast<long>(num("dis.entity_marking_character_set", 0)), e.dr.algorithm);
  LONGS_EQUAL(static_cast<long>(num("dis.entity_marking_character_set", 1)), e.marking.charset);
  UNSIGNED_LONGS_EQUAL(std::stoul(r["dis.capabilities"].at(0)), e.capabilities);
  DOUBLES_EQUAL(num("dis.entity_linear_velocity.x"), e.velocity_mps.x, 1e-5);
}

TEST(DisCodec, CapturedSetDataDecodesToWhatTsharkReports) {
  for (const char* name : {"SetDataPdu-vbs-script-cmd.raw", "SetDataPdu-multi-variable-datums.raw"}) {
    auto raw = keel::test::read_bytes(std::string("tests/net/vectors/") + name);
    CHECK(raw.has_value());
    AnyPdu any;
    LONGS_EQUAL(0, static_cast<int>(decode_one(*raw, any)));
    if (!keel::test::tshark_available()) FAIL("tshark/text2pcap not installed");
    std::string err;
    auto rows = keel::test::tshark_fields({*raw}, {"dis.pdu_type", "dis.request_id", "dis.num_fixed_data",
                                                   "dis.num_variable_data", "dis.datum_length"},
                                          err);
    if (!rows) FAIL(err.c_str());
    auto& r = (*rows)[0];
    LONGS_EQUAL(std::stol(r["dis.pdu_type"].at(0)), any.header.type);
    UNSIGNED_LONGS_EQUAL(std::stoul(r["dis.request_id"].at(0)), any.datum.request_id);
    UNSIGNED_LONGS_EQUAL(std::stoul(r["dis.num_fixed_data"].at(0)), any.datum.fixed_count);
    UNSIGNED_LONGS_EQUAL(std::stoul(r["dis.num_variable_data"].at(0)), any.datum.variable_count);
    uint32_t bytes = 0;
    for (const auto& bits : r["dis.datum_length"]) bytes += static_cast<uint32_t>((std::stoul(bits) + 7) / 8);
    UNSIGNED_LONGS_EQUAL(bytes, any.datum.variable_bytes);
  }
}

TEST(DisCodec, CapturedRadioAndEmissionPdusAreUnsupportedNotRefused) {
  for (const char* name : {"SignalPdu.raw", "TransmitterPdu.raw", "ElectromagneticEmissionPdu-single-system.raw"}) {
    auto raw = keel::test::read_bytes(std::string("tests/net/vectors/") + name);
    CHECK(raw.has_value());
    AnyPdu any;
    int calls = 0;
    Error got = Error::kOk;
    decode_datagram(*raw, any, [&](Error e, const AnyPdu&, std::span<const uint8_t>) {
      ++calls;
      got = e;
    });
    LONGS_EQUAL(1, calls);
    LONGS_EQUAL(static_cast<int>(Error::kUnsupported), static_cast<int>(got));
  }
}

TEST(DisCodec, DatagramWithBadFramingIsRefusedWhole) {
  // A good ES followed by a PDU cut short: nothing of the datagram is used.
  Bytes b = reference_bytes();
  Bytes two = b;
  two.insert(two.end(), b.begin(), b.begin() + 100);
  AnyPdu any;
  int calls = 0;
  Error got = Error::kOk;
  decode_datagram(two, any, [&](Error e, const AnyPdu&, std::span<const uint8_t>) {
    ++calls;
    got = e;
  });
  LONGS_EQUAL(1, calls);
  LONGS_EQUAL(static_cast<int>(Error::kTruncated), static_cast<int>(got));
  two = b;
  two.push_back(7);  // one stray byte
  calls = 0;
  decode_datagram(two, any, [&](Error e, const AnyPdu&, std::span<const uint8_t>) {
    ++calls;
    got = e;
  });
  LONGS_EQUAL(1, calls);
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(got));
}

// Issue 15 item 16: a header length shorter than its datagram leaves a tail that is not a
// PDU; it is dis.length_mismatch (README), not dis.unknown_version of a "second PDU".
TEST(DisCodec, HeaderLengthShorterThanTheDatagramIsALengthMismatch) {
  Bytes b = reference_bytes();
  b[8] = 0;
  b[9] = 120;  // header says 120 of the 144 bytes: a 24-byte tail with no valid header
  b[120] = 0x31;  // the tail's "version" byte: not 5, 6 or 7
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(decode_bytes(b)));
  b = reference_bytes();
  b.insert(b.end(), 40, 0);  // 40 zero bytes after a complete PDU ("version 0")
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(decode_bytes(b)));
}

// Issue 15 item 21: the public decode() checks the header length against the bytes it was
// given (decode_datagram's framing never lets such a PDU through, so only a direct call
// reaches the check).
TEST(DisCodec, PublicDecodeChecksTheHeaderLengthAgainstItsInput) {
  const Bytes good = reference_bytes();
  EntityState es;
  LONGS_EQUAL(static_cast<int>(Error::kOk), static_cast<int>(decode(good, es)));
  Bytes longer = good;
  longer.resize(160, 0);  // 160 bytes given, header says 144
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(decode(longer, es)));
  Bytes claims_more = good;
  claims_more[9] = 160;  // header says 160, 144 given
  LONGS_EQUAL(static_cast<int>(Error::kTruncated), static_cast<int>(decode(claims_more, es)));
  Bytes claims_less = good;
  claims_less[9] = 140;  // header says 140 of the 144 given: the marking/capabilities tail
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch), static_cast<int>(decode(claims_less, es)));
  // The same for the siman decoders, which have no variable part to catch it otherwise.
  StopFreeze sf;
  sf.header.version = 7;
  std::array<uint8_t, kStopFreezeSize + 8> buf{};
  const size_t n = encode(sf, buf);
  UNSIGNED_LONGS_EQUAL(kStopFreezeSize, n);
  StopFreeze back;
  LONGS_EQUAL(static_cast<int>(Error::kOk),
              static_cast<int>(decode(std::span<const uint8_t>(buf.data(), n), back)));
  buf[9] = static_cast<uint8_t>(kStopFreezeSize - 4);
  LONGS_EQUAL(static_cast<int>(Error::kLengthMismatch),
              static_cast<int>(decode(std::span<const uint8_t>(buf.data(), n), back)));
}
