// The CAN port: one bus attachment (a SocketCAN interface, a cannelloni UDP tunnel, or an
// in-process bus for tests), used by one I/O thread (hal/can/can_bus.hpp) only.
//
// Contract
//  - open() is configure phase: it may allocate and fails with a reason naming the
//    interface or address. Everything else is run phase: non-blocking, allocation-free.
//  - receive() returns at once with up to out.size() frames (batched: one recvmmsg on
//    the socket backends). Error frames are returned too (kCanError) and also drive the
//    port's bus state, except on a remote bridge (cannelloni): there an error frame reports
//    the peer's bus, unauthenticated, so it is counted and kept as the advisory
//    remote_state() (note_remote_error_frame), flagged kCanBridged for the caller, and
//    never drives state() (bus-off would pause Keel's sending). Acceptance filters are applied in the backend (in the kernel for
//    SocketCAN, in the port for the others), so rejected ids never reach the caller.
//  - send() returns at once with how many of `frames` the transport accepted (in order);
//    the rest found the transmit queue full and stay with the caller, whose policy
//    (CanBus: replace same id / drop oldest / drop newest) decides and counts.
//  - poll_fd(): a descriptor that is readable when receive() has something, or -1 when
//    the caller must poll on a timer (in-process bus).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hal/can/can_frame.hpp"

namespace keel::hal {

// Accepts a data frame when (frame.id & mask) == (id & mask) and the id format matches
// (SocketCAN's can_filter with CAN_EFF_FLAG in the mask). An empty filter list accepts all.
struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
  bool extended = false;
};

enum class BusState : uint8_t { kActive = 0, kWarning = 1, kPassive = 2, kBusOff = 3 };
const char* bus_state_name(BusState s) noexcept;
// The bus state after error frame `f` (CAN_ERR_BUSOFF, _RESTARTED, controller status) from
// `before`; `before` when the frame says nothing about the state.
BusState next_bus_state(BusState before, const CanFrame& f) noexcept;

struct CanPortConfig {
  std::vector<CanFilter> filters;
  bool fd = true;              // accept and send CAN FD frames when the interface can
  bool error_frames = true;    // subscribe to error frames (bus state, bus-off)
  bool timestamps = true;      // kernel receive timestamps (SO_TIMESTAMPING/SO_TIMESTAMPNS)
  int sndbuf_bytes = 0;        // 0: the OS default socket send buffer
  int rcvbuf_bytes = 1 << 20;  // socket receive buffer (SO_RCVBUFFORCE, else SO_RCVBUF capped
                               // by net.core.rmem_max): ~130 ms of a saturated tunnel

};

// Counters kept by a port (I/O statistics: never part of the state hash).
struct CanPortCounters {
  std::atomic<uint64_t> rx_frames{0};
  std::atomic<uint64_t> rx_error_frames{0};
  std::atomic<uint64_t> rx_remote_error_frames{0};  // from a remote bridge: advisory only
  std::atomic<uint64_t> remote_bus_off{0};          // the peer's reports of entering bus-off
  std::atomic<uint64_t> rx_filtered{0};     // refused by an acceptance filter in the port
  std::atomic<uint64_t> rx_malformed{0};    // bad datagram or frame from the transport
  std::atomic<uint64_t> rx_os_dropped{0};   // dropped by the OS queue (SO_RXQ_OVFL)
  std::atomic<uint64_t> rx_seq_gaps{0};     // cannelloni: datagrams missing by sequence
  std::atomic<uint64_t> rx_foreign{0};      // cannelloni: datagrams from another peer
  std::atomic<uint64_t> tx_frames{0};
  std::atomic<uint64_t> tx_queue_full{0};   // send() calls that stopped on a full queue
  std::atomic<uint64_t> tx_errors{0};       // other send failures (frame dropped)
  std::atomic<uint64_t> bus_off{0};         // entries into bus-off
  std::atomic<uint64_t> restarts{0};        // recoveries from bus-off
};

class CanPort {
 public:
  virtual ~CanPort() = default;
  // Configure phase. false and `error` when the port cannot be opened.
  virtual bool open(const CanPortConfig& cfg, std::string& error) = 0;
  virtual size_t receive(std::span<RxFrame> out) noexcept = 0;
  virtual size_t send(std::span<const CanFrame> frames) noexcept = 0;
  [[nodiscard]] virtual int poll_fd() const noexcept { return -1; }
  // Interface name for logs ("vcan0", "cannelloni", "inproc").
  [[nodiscard]] virtual const std::string& name() const noexcept = 0;
  [[nodiscard]] virtual bool fd_capable() const noexcept = 0;
  // Asks the controller to leave bus-off (SocketCAN: netlink IFLA_CAN_RESTART). false when
  // the backend cannot restart by itself (vcan, the tunnels): the bus recovers when the
  // next frame gets through.
  virtual bool restart() noexcept { return false; }

  [[nodiscard]] BusState state() const noexcept { return state_.load(std::memory_order_relaxed); }
  // What a remote bridge last reported of its bus (advisory; kActive when it never did).
  [[nodiscard]] BusState remote_state() const noexcept { return remote_state_.load(std::memory_order_relaxed); }
  [[nodiscard]] const CanPortCounters& counters() const noexcept { return counters_; }

  // Applies an error frame to the bus state (shared by every backend).
  void note_error_frame(const CanFrame& f) noexcept;
  // An error frame a remote bridge forwarded: counted, kept as remote_state(); state() untouched.
  void note_remote_error_frame(const CanFrame& f) noexcept;
  // A data frame got through: a bus that was off is evidently back.
  void note_traffic() noexcept;

 protected:
  CanPortCounters counters_;
  std::atomic<BusState> state_{BusState::kActive};
  std::atomic<BusState> remote_state_{BusState::kActive};
};

// Software acceptance filter (the backends without kernel filtering use it).
bool accept(std::span<const CanFilter> filters, const CanFrame& f) noexcept;

// Wall clock for receive/send times (CLOCK_REALTIME ns), for backends without timestamps.
int64_t can_wall_time_ns() noexcept;

// What `keel run --can SPEC` names. Parses "socketcan:IFACE", "cannelloni:HOST:PORT[:LOCALPORT]",
// "inproc" and "inproc:NAME"; false and `error` (saying what is allowed) otherwise.
struct CanSpec {
  enum class Kind { kSocketCan, kCannelloni, kInproc } kind = Kind::kInproc;
  std::string iface;       // socketcan interface, or inproc bus name
  std::string host;        // cannelloni peer
  uint16_t port = 0;       // cannelloni peer port
  uint16_t local_port = 0; // cannelloni local port (default: port)
};
bool parse_can_spec(const std::string& spec, CanSpec& out, std::string& error);

// Creates (does not open) the port a spec names.
std::unique_ptr<CanPort> make_can_port(const CanSpec& spec);

}  // namespace keel::hal
