// hal/can: frame wire layout, candump format, cannelloni codec and loopback UDP transport,
// the in-process bus, and CanBus (rings, full-queue policy, bus-off and recovery).
#include <CppUTest/TestHarness.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

#include "hal/can/can_bus.hpp"
#include "hal/can/can_replay.hpp"
#include "hal/can/candump.hpp"
#include "hal/can/cannelloni_port.hpp"
#include "hal/can/inproc_port.hpp"
#include "kernel/alloc_counter.hpp"

using namespace keel;
using namespace keel::hal;

namespace {

CanFrame classic(uint32_t id, std::initializer_list<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(bytes.size());
  size_t i = 0;
  for (uint8_t b : bytes) f.data[i++] = b;
  return f;
}

CanFrame fd_frame(uint32_t id, size_t len, bool extended) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(len);
  f.flags = static_cast<uint8_t>(kCanFd | kCanBrs | (extended ? kCanExtended : 0));
  for (size_t i = 0; i < len; ++i) f.data[i] = static_cast<uint8_t>(i * 7 + 1);
  return f;
}

CanFrame error_frame(uint32_t cls, uint8_t ctrl = 0) {
  CanFrame f;
  f.id = cls;
  f.flags = kCanError;
  f.len = 8;
  f.data[1] = ctrl;
  return f;
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.flags == b.flags &&
         std::memcmp(a.data.data(), b.data.data(), a.len) == 0;
}

// Waits (bounded) until `pred` holds; the I/O thread runs on the wall clock.
template <typename P>
bool eventually(P pred, int ms = 3000) {
  for (int i = 0; i < ms; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

// A UDP port on the loopback that is free right now (the OS picks it).
uint16_t free_udp_port() {
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  (void)bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  close(s);
  return ntohs(a.sin_port);
}

}  // namespace

TEST_GROUP(CanFrameWire){};

TEST(CanFrameWire, RoundTripsClassicFdRemoteAndErrorFrames) {
  const CanFrame frames[] = {classic(0x123, {1, 2, 3}), classic(0x7FF, {}), fd_frame(0x1ABCDEF0, 64, true),
                             fd_frame(0x100, 12, false), error_frame(kCanErrBusOff)};
  for (const CanFrame& f : frames) {
    std::array<uint8_t, kCanWireMax> w{};
    const size_t n = to_wire(f, w);
    CHECK_EQUAL(kCanWireHeader + f.len, n);
    CanFrame g;
    CHECK(from_wire({w.data(), n}, g) == WireError::kOk);
    CHECK(same(f, g));
  }
}

TEST(CanFrameWire, RefusesTruncatedMismatchedAndMalformedInputs) {
  CanFrame f = classic(0x123, {1, 2, 3});
  std::array<uint8_t, kCanWireMax> w{};
  const size_t n = to_wire(f, w);
  CanFrame g;
  CHECK(from_wire({w.data(), 5}, g) == WireError::kTruncated);
  CHECK(from_wire({w.data(), n - 1}, g) == WireError::kLengthMismatch);
  w[0] = 0x00;
  w[1] = 0x08;  // id 0x800 does not fit 11 bits
  CHECK(from_wire({w.data(), n}, g) == WireError::kMalformed);
  CanFrame bad = fd_frame(0x100, 12, false);
  bad.len = 13;  // not an FD length
  const size_t m = to_wire(bad, w);
  CHECK(from_wire({w.data(), m}, g) == WireError::kMalformed);
}

TEST(CanFrameWire, FdLengthsAndDlcCodes) {
  CHECK_EQUAL(9, fd_len_to_dlc(12));
  CHECK_EQUAL(15, fd_len_to_dlc(64));
  CHECK_EQUAL(48, fd_dlc_to_len(14));
  CHECK_FALSE(valid_fd_len(9));
  CHECK_TRUE(valid_fd_len(20));
}

TEST_GROUP(Candump){};

TEST(Candump, FormatsLinesExactlyAsCandumpLogDoes) {
  char buf[kCandumpLineMax];
  size_t n = format_candump_line(1700000000020000000, "vcan0", classic(0x100, {0x64, 0x00, 0xFF}), buf);
  STRCMP_EQUAL("(1700000000.020000) vcan0 100#6400FF\n", std::string(buf, n).c_str());
  CanFrame e = classic(0x1234567, {0xDE, 0xAD});
  e.flags = kCanExtended;
  n = format_candump_line(5'000'001'000, "can0", e, buf);
  STRCMP_EQUAL("(5.000001) can0 01234567#DEAD\n", std::string(buf, n).c_str());
  n = format_candump_line(0, "vcan0", error_frame(kCanErrBusOff), buf);
  STRCMP_EQUAL("(0.000000) vcan0 20000040#0000000000000000\n", std::string(buf, n).c_str());
  CanFrame fd = fd_frame(0x123, 12, false);
  n = format_cansend(fd, buf);
  STRCMP_EQUAL("123##101080F", std::string(buf, 12).c_str());
  CHECK_EQUAL(3 + 2 + 1 + 24u, n);
  CanFrame r = classic(0x321, {});
  r.flags = kCanRemote;
  r.len = 4;
  n = format_cansend(r, buf);
  STRCMP_EQUAL("321#R4", std::string(buf, n).c_str());
}

TEST(Candump, ParsesWhatItFormatsAndWhatCanUtilsWrites) {
  const CanFrame frames[] = {classic(0x100, {0x64, 0, 0xFF}), fd_frame(0x1ABCDEF0, 48, true),
                             error_frame(kCanErrController, kCanCtrlTxPassive), classic(0x7FF, {})};
  for (const CanFrame& f : frames) {
    char buf[kCandumpLineMax];
    const size_t n = format_candump_line(1700000000123456000, "vcan0", f, buf);
    std::string err;
    auto r = parse_candump_line(std::string_view(buf, n), err);
    CHECK_TRUE_TEXT(r.has_value(), err.c_str());
    CHECK_EQUAL(1700000000123456000, r->t_ns);
    STRCMP_EQUAL("vcan0", r->iface.c_str());
    CHECK(same(f, r->frame));
  }
  std::string err;
  auto dotted = parse_candump_line("(1.000000) can1 1F334455#11.22.33", err);
  CHECK(dotted.has_value());
  CHECK_EQUAL(0x1F334455u, dotted->frame.id);
  CHECK_TRUE(dotted->frame.extended());
  CHECK_EQUAL(3, dotted->frame.len);
}

// A bus state a cannelloni peer reported (kCanBridged, issue 15 item 11) stays advisory
// through --can-log and --can-replay: the log line says "bridged" and reads back flagged,
// not as Keel's own bus going off.
TEST(Candump, ABridgedErrorFrameIsLoggedAsBridgedAndReadsBackBridged) {
  CanFrame off = error_frame(kCanErrBusOff);
  off.flags = static_cast<uint8_t>(off.flags | kCanBridged);
  char buf[kCandumpLineMax];
  const size_t n = format_candump_line(0, "vcan0", off, buf);
  STRCMP_EQUAL("(0.000000) vcan0 20000040#0000000000000000 bridged\n", std::string(buf, n).c_str());
  std::string err;
  auto r = parse_candump_line(std::string_view(buf, n), err);
  CHECK_TRUE_TEXT(r.has_value(), err.c_str());
  CHECK_TRUE(r->frame.error());
  CHECK_TRUE(r->frame.bridged());
  CHECK(same(off, r->frame));
  auto local = parse_candump_line("(0.000000) vcan0 20000040#0000000000000000 R", err);
  CHECK_TRUE_TEXT(local.has_value(), err.c_str());
  CHECK_FALSE(local->frame.bridged());
  CHECK_FALSE(parse_candump_line("(0.000000) vcan0 100#00 bridged", err).has_value());
  STRCMP_CONTAINS("error frame", err.c_str());
}

TEST(Candump, ErrorsSayWhatIsWrong) {
  std::string err;
  CHECK_FALSE(parse_candump_line("1.0 vcan0 100#00", err).has_value());
  CHECK(err.find("seconds") != std::string::npos);
  CHECK_FALSE(parse_candump_line("(1.000000) vcan0 1000#00", err).has_value());
  CHECK(err.find("3 (11-bit) or 8 (29-bit)") != std::string::npos);
  CHECK_FALSE(parse_candump_line("(1.000000) vcan0 100#001122334455667788", err).has_value());
  CHECK(err.find("more than 8") != std::string::npos);
  CHECK_FALSE(parse_candump_line("(1.000000) vcan0 100##1001122334455667788", err).has_value());
  CHECK(err.find("not a CAN FD length") != std::string::npos);
}

// Regression (tools/fuzz/candump, issue 16): a timestamp of 10700000000 s overflowed int64
// nanoseconds (signed overflow: undefined behaviour); beyond kMaxCandumpSeconds is refused.
TEST(Candump, TimestampsBeyondInt64NanosecondsAreRefused) {
  std::string err;
  CHECK_FALSE(parse_candump_line("(10700000000.000000) vcan0 100#00", err).has_value());
  CHECK_TEXT(err.find("timestamp beyond 9223372035 s") != std::string::npos, err.c_str());
  CHECK_FALSE(parse_candump_line("(99999999999999999999999.000000) vcan0 100#00", err).has_value());
  auto last = parse_candump_line("(9223372035.999999) vcan0 100#00", err);
  CHECK_TEXT(last.has_value(), err.c_str());
  LONGS_EQUAL(9'223'372'035'999'999'000, last->t_ns);
}

// Regressions (tools/fuzz/candump): "24691356#R" (the error flag 0x20000000 in the id and a
// remote request) was accepted as a frame hal::valid refuses, and "40000080#0004000000" as
// a remote request with data; both are errors now, and whatever the reader accepts is a
// valid frame.
TEST(Candump, AnErrorFrameCannotBeARemoteRequestNorARemoteRequestCarryData) {
  std::string err;
  CanFrame f;
  CHECK_FALSE(parse_cansend("24691356#R", f, err));
  CHECK_TEXT(err.find("an error frame cannot be a remote request") != std::string::npos, err.c_str());
  CHECK_FALSE(parse_candump_line("(1.000000) vcan0 20000040#r8", err).has_value());
  // "40000080#0004000000": the remote-request flag in the identifier and data bytes.
  CHECK_FALSE(parse_cansend("40000080#0004000000", f, err));
  CHECK_TEXT(err.find("remote-request flag") != std::string::npos, err.c_str());
  CHECK_FALSE(parse_cansend("40000080##1DEADBEEF", f, err));
  for (const char* ok : {"12345678#R", "123#R8", "20000040#0000000000000000", "7FF#", "123##1DEADBEEF", "40000080#",
                         "40000080#R2"}) {
    CHECK_TEXT(parse_cansend(ok, f, err), ok);
    CHECK_TEXT(valid(f), ok);
  }
}

TEST(Candump, ReadFileNamesTheLine) {
  char path[] = "/tmp/keel-candump-XXXXXX";
  const int fd = mkstemp(path);
  CHECK(fd >= 0);
  const char text[] = "(1.000000) vcan0 100#01\n# comment\n\n(1.010000) vcan0 10G#01\n";
  CHECK(write(fd, text, sizeof text - 1) == static_cast<ssize_t>(sizeof text - 1));
  close(fd);
  std::vector<CandumpRecord> recs;
  std::string err;
  CHECK_FALSE(read_candump_file(path, recs, err));
  STRCMP_CONTAINS(":4: ", err.c_str());
  unlink(path);
}

TEST_GROUP(Cannelloni){};

TEST(Cannelloni, EncodesTheDocumentedByteLayout) {
  const CanFrame frames[] = {classic(0x123, {0xAA, 0xBB}), fd_frame(0x1ABCDEF0, 12, true)};
  std::array<uint8_t, 256> out{};
  size_t used = 0;
  const size_t n = cannelloni_encode(frames, 7, out, used);
  CHECK_EQUAL(2u, used);
  CHECK_EQUAL(5u + (5 + 2) + (6 + 12), n);
  const uint8_t expect_head[] = {2, 0, 7, 0, 2, 0x00, 0x00, 0x01, 0x23, 2, 0xAA, 0xBB,
                                 0x9A, 0xBC, 0xDE, 0xF0, 0x80 | 12, 0x01};
  MEMCMP_EQUAL(expect_head, out.data(), sizeof expect_head);
  std::array<CanFrame, 8> back{};
  const auto d = cannelloni_decode({out.data(), n}, back);
  CHECK_TRUE(d.ok);
  CHECK_EQUAL(7, d.seq);
  CHECK_EQUAL(2u, d.frames);
  CHECK(same(frames[0], back[0]));
  CHECK(same(frames[1], back[1]));
}

TEST(Cannelloni, RefusesWrongVersionAndTruncatedFrames) {
  const CanFrame frames[] = {classic(0x123, {1, 2, 3, 4})};
  std::array<uint8_t, 64> out{};
  size_t used = 0;
  const size_t n = cannelloni_encode(frames, 0, out, used);
  std::array<CanFrame, 4> back{};
  CHECK_FALSE(cannelloni_decode({out.data(), n - 1}, back).ok);
  out[0] = 1;
  CHECK_FALSE(cannelloni_decode({out.data(), n}, back).ok);
}

// Issue 15 item 11: a cannelloni peer's error frames describe its bus, unauthenticated.
// An injected bus-off must not put Keel's port in bus-off (which pauses its sending): it is
// counted, kept as the advisory remote state and handed on flagged kCanBridged.
TEST(Cannelloni, ErrorFramesFromThePeerAreAdvisoryAndNeverDriveTheBusState) {
  CanPortConfig cfg;
  std::string err;
  const uint16_t pa = free_udp_port();
  const uint16_t pb = free_udp_port();
  CannelloniPort peer("127.0.0.1", pb, pa);
  CannelloniPort keel("127.0.0.1", pa, pb);
  CHECK_TRUE_TEXT(peer.open(cfg, err), err.c_str());
  CHECK_TRUE_TEXT(keel.open(cfg, err), err.c_str());
  const CanFrame forged[] = {error_frame(kCanErrController, kCanCtrlTxPassive), error_frame(kCanErrBusOff),
                             error_frame(kCanErrBusOff)};
  CHECK_EQUAL(3u, peer.send(forged));
  std::array<RxFrame, 8> rx{};
  size_t got = 0;
  bool flagged = true;
  CHECK(eventually([&] {
    const size_t n = keel.receive(rx);
    for (size_t i = 0; i < n; ++i) flagged = flagged && rx[i].frame.error() && rx[i].frame.bridged();
    got += n;
    return got >= 3;
  }));
  CHECK_EQUAL(3u, got);
  CHECK_TRUE(flagged);
  CHECK(keel.state() == BusState::kActive);
  CHECK_EQUAL(0u, keel.counters().bus_off.load());
  CHECK_EQUAL(0u, keel.counters().rx_error_frames.load());
  CHECK_EQUAL(3u, keel.counters().rx_remote_error_frames.load());
  CHECK_EQUAL(1u, keel.counters().remote_bus_off.load());
  CHECK(keel.remote_state() == BusState::kBusOff);
  // A data frame through the bridge: the remote bus is evidently back.
  const CanFrame data[] = {classic(0x42, {1})};
  CHECK_EQUAL(1u, peer.send(data));
  CHECK(eventually([&] { return keel.receive(rx) == 1; }));
  CHECK(keel.remote_state() == BusState::kActive);
  CHECK(keel.state() == BusState::kActive);
  // The flag survives the kCanFrame wire layout (what the input log records) and is
  // refused on a data frame.
  std::array<uint8_t, kCanWireMax> w{};
  CanFrame back;
  CanFrame b = error_frame(kCanErrBusOff);
  b.flags = static_cast<uint8_t>(b.flags | kCanBridged);
  CHECK(from_wire({w.data(), to_wire(b, w)}, back) == WireError::kOk);
  CHECK_TRUE(back.bridged());
  CanFrame d = classic(0x42, {1});
  d.flags = kCanBridged;
  CHECK(from_wire({w.data(), to_wire(d, w)}, back) == WireError::kMalformed);
}

TEST(Cannelloni, BurstArrivesCompleteInOrderWithTimestamps) {
  CanPortConfig cfg;
  std::string err;
  const uint16_t pa = free_udp_port();
  const uint16_t pb = free_udp_port();
  CannelloniPort a("127.0.0.1", pb, pa);
  CannelloniPort b("127.0.0.1", pa, pb);
  CHECK_TRUE_TEXT(a.open(cfg, err), err.c_str());
  CHECK_TRUE_TEXT(b.open(cfg, err), err.c_str());
  std::array<CanFrame, 500> burst{};
  for (size_t i = 0; i < burst.size(); ++i) {
    burst[i] = i % 50 == 0 ? fd_frame(0x200, 64, false) : classic(static_cast<uint32_t>(i % 0x7FF), {uint8_t(i), uint8_t(i >> 8)});
  }
  CHECK_EQUAL(burst.size(), a.send(burst));
  std::array<RxFrame, 64> rx{};
  size_t got = 0;
  bool in_order = true;
  const int64_t t0 = can_wall_time_ns();
  CHECK(eventually([&] {
    const size_t n = b.receive(rx);
    for (size_t i = 0; i < n; ++i) {
      if (!same(rx[i].frame, burst[got + i])) in_order = false;
      if (rx[i].rx_time_ns < t0 - 1'000'000'000) in_order = false;
    }
    got += n;
    return got >= burst.size();
  }));
  CHECK_EQUAL(burst.size(), got);
  CHECK_TRUE(in_order);
  CHECK_EQUAL(0u, b.counters().rx_seq_gaps.load());
  CHECK_EQUAL(0u, b.counters().rx_malformed.load());
  // Datagrams from anyone but the peer are ignored and counted.
  CannelloniPort stranger("127.0.0.1", pb, 0);
  CHECK_TRUE_TEXT(stranger.open(cfg, err), err.c_str());
  const CanFrame one[] = {classic(0x42, {1})};
  CHECK_EQUAL(1u, stranger.send(one));
  CHECK(eventually([&] {
    (void)b.receive(rx);
    return b.counters().rx_foreign.load() == 1;
  }));
}

TEST_GROUP(InprocBus){};

TEST(InprocBus, DeliversToOthersNotToSelfAndAppliesFilters) {
  auto bus = std::make_shared<InprocBus>();
  InprocPort a(bus), b(bus), c(bus);
  CanPortConfig any;
  CanPortConfig only_0x1x;
  only_0x1x.filters.push_back({0x010, 0x7F0, false});
  std::string err;
  CHECK(a.open(any, err));
  CHECK(b.open(any, err));
  CHECK(c.open(only_0x1x, err));
  const CanFrame f[] = {classic(0x012, {1}), classic(0x123, {2})};
  CHECK_EQUAL(2u, a.send(f));
  std::array<RxFrame, 8> rx{};
  CHECK_EQUAL(0u, a.receive(rx));
  CHECK_EQUAL(2u, b.receive(rx));
  CHECK_EQUAL(1u, c.receive(rx));
  CHECK_EQUAL(0x012u, rx[0].frame.id);
  CHECK_EQUAL(1u, c.counters().rx_filtered.load());
}

TEST(InprocBus, ErrorFramesDriveBusStateAndTrafficRecovers) {
  auto bus = std::make_shared<InprocBus>();
  InprocPort a(bus), b(bus);
  std::string err;
  CHECK(a.open({}, err));
  CHECK(b.open({}, err));
  bus->inject(error_frame(kCanErrController, kCanCtrlTxWarning));
  CHECK(a.state() == BusState::kWarning);
  bus->inject(error_frame(kCanErrController, kCanCtrlTxPassive));
  CHECK(a.state() == BusState::kPassive);
  bus->inject(error_frame(kCanErrBusOff));
  CHECK(a.state() == BusState::kBusOff);
  CHECK_EQUAL(1u, a.counters().bus_off.load());
  bus->inject(error_frame(kCanErrRestarted));
  CHECK(a.state() == BusState::kActive);
  CHECK_EQUAL(1u, a.counters().restarts.load());
  STRCMP_EQUAL("bus-off", bus_state_name(BusState::kBusOff));
}

TEST_GROUP(CanSpec){};

TEST(CanSpec, ParsesEveryBackendAndExplainsMistakes) {
  CanSpec s;
  std::string err;
  CHECK(parse_can_spec("socketcan:vcan0", s, err));
  CHECK(s.kind == CanSpec::Kind::kSocketCan);
  STRCMP_EQUAL("vcan0", s.iface.c_str());
  CHECK(parse_can_spec("cannelloni:127.0.0.1:20000", s, err));
  CHECK(s.kind == CanSpec::Kind::kCannelloni);
  CHECK_EQUAL(20000, s.port);
  CHECK_EQUAL(20000, s.local_port);
  CHECK(parse_can_spec("cannelloni:[::1]:20000:20001", s, err));
  STRCMP_EQUAL("::1", s.host.c_str());
  CHECK_EQUAL(20001, s.local_port);
  CHECK(parse_can_spec("inproc", s, err));
  CHECK(s.kind == CanSpec::Kind::kInproc);
  CHECK_FALSE(parse_can_spec("cannelloni:localhost", s, err));
  STRCMP_CONTAINS("HOST:PORT", err.c_str());
  CHECK_FALSE(parse_can_spec("cannelloni:localhost:70000", s, err));
  STRCMP_CONTAINS("1..65535", err.c_str());
  CHECK_FALSE(parse_can_spec("peak:can0", s, err));
  STRCMP_CONTAINS("allowed: socketcan:IFACE", err.c_str());
}

TEST_GROUP(CanBus){};

namespace {

struct Rig {
  std::shared_ptr<InprocBus> bus = std::make_shared<InprocBus>();
  InprocPort* keel_port = nullptr;
  std::unique_ptr<CanBus> can;
  InprocPort console{bus, "console"};
  explicit Rig(CanBusConfig cfg = {}) {
    auto p = std::make_unique<InprocPort>(bus, "keel");
    keel_port = p.get();
    can = std::make_unique<CanBus>(std::move(p), std::move(cfg));
    std::string err;
    CHECK_TRUE_TEXT(can->open(err), err.c_str());
    CHECK(console.open({}, err));
    can->start();
  }
};

}  // namespace

TEST(CanBus, ReceivedFramesBecomeCanFrameInputsInOrder) {
  Rig rig;
  std::vector<CanFrame> sent;
  for (uint32_t i = 0; i < 100; ++i) sent.push_back(classic(0x100 + i, {uint8_t(i)}));
  CHECK_EQUAL(sent.size(), rig.console.send(sent));
  auto batch = std::make_unique<kernel::InputBatch>();
  size_t got = 0;
  bool ordered = true;
  CHECK(eventually([&] {
    batch->clear(0);
    rig.can->poll(0, 0, *batch);
    for (size_t i = 0; i < batch->size(); ++i) {
      const auto in = (*batch)[i];
      CanFrame f;
      if (in.header.kind != kernel::InputKind::kCanFrame || from_wire(in.bytes, f) != WireError::kOk ||
          !same(f, sent[got + i])) {
        ordered = false;
      }
    }
    got += batch->size();
    return got >= sent.size();
  }));
  CHECK_EQUAL(sent.size(), got);
  CHECK_TRUE(ordered);
}

TEST(CanBus, TransmitReachesTheBusAndLogsCandumpLines) {
  char path[] = "/tmp/keel-canlog-XXXXXX";
  close(mkstemp(path));
  CanBusConfig cfg;
  cfg.log_path = path;
  {
    Rig rig(cfg);
    CHECK(rig.can->transmit(classic(0x500, {1, 2, 3})));
    rig.can->flush();
    std::array<RxFrame, 4> rx{};
    size_t n = 0;
    CHECK(eventually([&] { return (n = rig.console.receive(rx)) > 0; }));
    CHECK_EQUAL(1u, n);
    CHECK_EQUAL(0x500u, rx[0].frame.id);
    CHECK_EQUAL(1u, rig.console.send(std::array{classic(0x123, {9})}));
    CHECK(eventually([&] { return rig.can->counters().log_lines.load() == 2; }));
    rig.can->stop();
  }
  std::vector<CandumpRecord> recs;
  std::string err;
  CHECK_TRUE_TEXT(read_candump_file(path, recs, err), err.c_str());
  CHECK_EQUAL(2u, recs.size());
  STRCMP_EQUAL("keel", recs[0].iface.c_str());
  unlink(path);
}

TEST(CanBus, FullTransmitQueueReplacesSameIdThenDropsOldest) {
  CanBusConfig cfg;
  cfg.tx_policy = TxFullPolicy::kReplaceSameId;
  Rig rig(cfg);
  rig.keel_port->set_tx_credit(0);  // the controller accepts nothing: frames wait
  for (size_t i = 0; i < CanBus::kPendingMax; ++i) {
    CHECK(rig.can->transmit(classic(static_cast<uint32_t>(0x100 + i), {1})));
  }
  rig.can->flush();
  CHECK(eventually([&] { return rig.can->pending() == CanBus::kPendingMax; }));
  CHECK(rig.can->transmit(classic(0x105, {2})));  // same id as a waiting frame: replaces it
  CHECK(rig.can->transmit(classic(0x700, {3})));  // new id: the oldest (0x100) is dropped
  rig.can->flush();
  CHECK(eventually([&] { return rig.can->counters().tx_dropped.load() == 1; }));
  CHECK_EQUAL(1u, rig.can->counters().tx_replaced.load());
  rig.keel_port->set_tx_credit(-1);
  std::array<RxFrame, 512> rx{};
  size_t got = 0;
  CHECK(eventually([&] {
    got += rig.console.receive({rx.data() + got, rx.size() - got});
    return got == CanBus::kPendingMax;
  }));
  CHECK_EQUAL(0x101u, rx[0].frame.id);  // 0x100 was the one dropped
  CHECK_EQUAL(0x105u, rx[4].frame.id);
  CHECK_EQUAL(2, rx[4].frame.data[0]);  // the replacement's data
  CHECK_EQUAL(0x700u, rx[CanBus::kPendingMax - 1].frame.id);
}

TEST(CanBus, DropNewestPolicyKeepsTheQueuedFrames) {
  CanBusConfig cfg;
  cfg.tx_policy = TxFullPolicy::kDropNewest;
  Rig rig(cfg);
  rig.keel_port->set_tx_credit(0);
  for (size_t i = 0; i < CanBus::kPendingMax + 10; ++i) {
    CHECK(rig.can->transmit(classic(static_cast<uint32_t>(0x100 + i % 64), {uint8_t(i)})));
  }
  rig.can->flush();
  CHECK(eventually([&] { return rig.can->counters().tx_dropped.load() == 10; }));
  CHECK_EQUAL(0u, rig.can->counters().tx_replaced.load());
}

TEST(CanBus, BusOffPausesSendingThenProbesAndRecovers) {
  CanBusConfig cfg;
  cfg.restart_ms = 50;
  Rig rig(cfg);
  rig.bus->inject(error_frame(kCanErrBusOff));
  CHECK(rig.keel_port->state() == BusState::kBusOff);
  // The error frame reaches the kernel too (panels_can reports the bus state).
  auto batch = std::make_unique<kernel::InputBatch>();
  CHECK(eventually([&] {
    batch->clear(0);
    rig.can->poll(0, 0, *batch);
    return batch->size() == 1;
  }));
  CanFrame f;
  CHECK(from_wire((*batch)[0].bytes, f) == WireError::kOk);
  CHECK_TRUE(f.error());
  CHECK(rig.can->transmit(classic(0x500, {1})));
  CHECK(rig.can->transmit(classic(0x501, {2})));
  rig.can->flush();
  // After restart_ms a probe frame goes out; it gets through, so the bus is active again
  // and the other frame follows. (The console saw the bus-off error frame too: skip it.)
  size_t got = 0;
  CHECK(eventually([&] {
    std::array<RxFrame, 4> in{};
    const size_t n = rig.console.receive(in);
    for (size_t i = 0; i < n; ++i) got += in[i].frame.error() ? 0u : 1u;
    return got >= 2;
  }));
  CHECK_EQUAL(2u, got);
  CHECK(rig.keel_port->state() == BusState::kActive);
  CHECK_EQUAL(1u, rig.keel_port->counters().restarts.load());
  CHECK(rig.can->counters().restart_requests.load() >= 1);
}

TEST(CanBus, KernelSideNeverAllocates) {
  Rig rig;
  auto batch = std::make_unique<kernel::InputBatch>();
  std::vector<CanFrame> sent(200, classic(0x123, {1, 2}));
  CHECK_EQUAL(sent.size(), rig.console.send(sent));
  CHECK(eventually([&] { return rig.keel_port->counters().rx_frames.load() == 200; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto base = alloc::this_thread();
  for (int t = 0; t < 1000; ++t) {
    batch->clear(static_cast<uint64_t>(t));
    rig.can->poll(static_cast<uint64_t>(t), 0, *batch);
    (void)rig.can->transmit(classic(0x500, {uint8_t(t)}));
    rig.can->flush();
  }
  const auto d = alloc::delta(base);
  CHECK_EQUAL(0u, d.allocs);
  CHECK_EQUAL(0u, d.frees);
}

TEST_GROUP(CandumpReplay){};

TEST(CandumpReplay, ReleasesFramesWhenSimulatedTimeReachesThem) {
  char path[] = "/tmp/keel-replay-XXXXXX";
  const int fd = mkstemp(path);
  const char text[] = "(100.000000) vcan0 110#01\n(100.050000) vcan0 111#02\n(100.100000) vcan0 112#03\n";
  CHECK(write(fd, text, sizeof text - 1) == static_cast<ssize_t>(sizeof text - 1));
  close(fd);
  CandumpReplaySource src;
  std::string err;
  CHECK_TRUE_TEXT(src.load(path, 0, err), err.c_str());
  auto batch = std::make_unique<kernel::InputBatch>();
  batch->clear(0);
  src.poll(0, 0, *batch);
  CHECK_EQUAL(1u, batch->size());
  batch->clear(1);
  src.poll(1, 40'000'000, *batch);
  CHECK_EQUAL(0u, batch->size());
  batch->clear(2);
  src.poll(2, 100'000'000, *batch);
  CHECK_EQUAL(2u, batch->size());
  CHECK_TRUE(src.exhausted());
  unlink(path);
}

TEST(CandumpReplay, AStampEarlierThanItsPredecessorPlaysRightAfterIt) {
  // candump stamps sent and received frames at different points in the kernel, so a real
  // capture can step back a few microseconds; canplayer plays such files in file order.
  char path[] = "/tmp/keel-replay-XXXXXX";
  const int fd = mkstemp(path);
  const char text[] =
      "(100.000000) vcan0 110#01\n(100.050000) vcan0 111#02\n(100.049990) vcan0 112#03\n"
      "(100.100000) vcan0 113#04\n";
  CHECK(write(fd, text, sizeof text - 1) == static_cast<ssize_t>(sizeof text - 1));
  close(fd);
  CandumpReplaySource src;
  std::string err;
  CHECK_TRUE_TEXT(src.load(path, 0, err), err.c_str());
  CHECK_EQUAL(1u, src.backwards());
  auto batch = std::make_unique<kernel::InputBatch>();
  batch->clear(0);
  src.poll(0, 49'995'000, *batch);  // past 112's own stamp, before 111's: neither plays yet
  CHECK_EQUAL(1u, batch->size());
  batch->clear(1);
  src.poll(1, 50'000'000, *batch);  // 111, then 112 right after it, in file order
  CHECK_EQUAL(2u, batch->size());
  CHECK_EQUAL(0x11u, (*batch)[0].bytes[0]);
  CHECK_EQUAL(0x12u, (*batch)[1].bytes[0]);
  unlink(path);
}
