// DIS over UDP (IPv4): unicast, broadcast or multicast. Two I/O threads own the socket; the
// kernel thread only touches lock-free rings:
//   receive thread: recvmsg -> rx ring of whole datagrams (RxDatagram) -> DisRxSource::poll
//                   pushes them into the tick's InputBatch as kDisPdu (so they are logged and
//                   replayed; decoding and every refusal count happen in the kernel thread);
//   send thread:    kernel pushes encoded PDUs into the tx ring (DatagramSink::send) and
//                   writes an eventfd (non-blocking) -> the send thread, asleep in poll()
//                   until then, wakes and sendto()s. No PDU, no wake-up.
// Both threads sleep in poll() with no timeout; stop() wakes them through a second eventfd,
// so they leave at once.
// Nothing here blocks the kernel: a full ring drops (rx: the newest datagram; tx: the PDU)
// and counts it. Socket errors, datagrams over 8192 bytes and the kernel's own receive-
// buffer overflows (SO_RXQ_OVFL) are counted as I/O statistics (not simulation state).
// Configure phase: open() creates and binds the socket (errors name the address); start()
// spawns the threads; the destructor stops and joins them.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <thread>

#include "kernel/io_alarms.hpp"
#include "kernel/input.hpp"
#include "kernel/spsc_ring.hpp"
#include "net/dis/config.hpp"
#include "net/dis/pdu.hpp"

namespace keel::net::dis {

// Where the kernel thread hands encoded PDUs (the UDP transport, or a recorder in tests).
class DatagramSink {
 public:
  virtual ~DatagramSink() = default;
  // Never blocks; false when the datagram could not be queued (counted by the sink).
  virtual bool send(std::span<const uint8_t> datagram) noexcept = 0;
};

struct RxDatagram {
  int64_t rx_time_ns = 0;
  uint32_t size = 0;
  std::array<uint8_t, kMaxPduBytes> bytes{};
};
struct TxDatagram {
  uint32_t size = 0;
  std::array<uint8_t, kMaxPduBytes> bytes{};
};

struct TransportStats {
  uint64_t rx_datagrams = 0;
  uint64_t rx_ring_drops = 0;     // rx ring full: the kernel is behind
  uint64_t rx_oversize = 0;       // datagrams larger than 8192 bytes (not DIS)
  uint64_t rx_socket_drops = 0;   // dropped by the OS (receive buffer full, SO_RXQ_OVFL)
  uint64_t rx_errors = 0;
  uint64_t tx_datagrams = 0;
  uint64_t tx_ring_drops = 0;
  uint64_t tx_errors = 0;
  int last_errno = 0;
};

class UdpTransport final : public DatagramSink {
 public:
  static constexpr size_t kRxRing = 512;
  static constexpr size_t kTxRing = 128;

  // Creates, configures and binds the socket. nullptr and `error` (naming the address) on
  // failure.
  static std::unique_ptr<UdpTransport> open(const DisConfig& cfg, std::string& error);
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  // Configure (before start): the send thread raises kIoAlarmDisSend on a failed send and
  // clears it on the next datagram sent; may be null.
  void watch_alarms(kernel::IoAlarms* a) noexcept { alarms_ = a; }
  void start();  // spawns the I/O threads (configure phase)
  void stop() noexcept;

  bool send(std::span<const uint8_t> datagram) noexcept override;

  // Kernel thread (DisRxSource): oldest received datagram, or nullptr.
  [[nodiscard]] const RxDatagram* peek_rx() const noexcept { return rx_.peek(); }
  void pop_rx() noexcept { rx_.drop_front(); }

  [[nodiscard]] TransportStats stats() const noexcept;
  [[nodiscard]] uint16_t bound_port() const noexcept { return bound_port_; }

 private:
  UdpTransport() = default;
  void rx_loop() noexcept;
  void tx_loop() noexcept;
  void note_tx(ssize_t n) noexcept;  // send thread: counts one send's result

  int fd_ = -1;
  int tx_wake_fd_ = -1;  // eventfd: the kernel thread wrote a PDU (read by the send thread)
  int stop_fd_ = -1;     // eventfd: stop() (never read: stays readable for both threads)
  DisConfig cfg_;
  uint16_t bound_port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread rx_thread_, tx_thread_;
  kernel::SpscRing<RxDatagram, kRxRing> rx_;
  kernel::SpscRing<TxDatagram, kTxRing> tx_;
  RxDatagram rx_scratch_;  // receive thread only
  TxDatagram tx_scratch_;  // kernel thread only
  TxDatagram tx_out_;      // send thread only
  // Written by one thread each, read by any (relaxed: statistics).
  std::atomic<uint64_t> rx_datagrams_{0}, rx_ring_drops_{0}, rx_oversize_{0}, rx_socket_drops_{0}, rx_errors_{0};
  std::atomic<uint64_t> tx_datagrams_{0}, tx_ring_drops_{0}, tx_errors_{0};
  std::atomic<int> last_errno_{0};
  kernel::IoAlarms* alarms_ = nullptr;
};

// The InputSource that moves received datagrams into the tick (kind kDisPdu, channel 0), at
// most max_per_tick per tick (the rest wait in the ring).
class DisRxSource final : public kernel::InputSource {
 public:
  DisRxSource(UdpTransport& t, uint32_t max_per_tick) noexcept : t_(t), max_(max_per_tick) {}
  void poll(uint64_t tick, int64_t sim_time_ns, kernel::InputBatch& batch) noexcept override;

 private:
  UdpTransport& t_;
  uint32_t max_;
};

}  // namespace keel::net::dis
