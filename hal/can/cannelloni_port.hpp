// cannelloni UDP backend: CAN frames tunnelled over UDP in cannelloni's format (version 2),
// so a host without kernel CAN drives Keel, or a remote rig running `cannelloni` against
// its real bus does. Unicast to one configured peer; datagrams from any other address are
// counted (rx_foreign) and ignored. Loopback by default: the local socket binds to the
// loopback address when the peer is a loopback address, else to the wildcard address.
//
// Datagram (all big-endian): u8 version = 2, u8 op code (0 = DATA), u8 sequence number,
// u16 frame count, then per frame: u32 can_id (SocketCAN flags: EFF 0x80000000, RTR
// 0x40000000, ERR 0x20000000), u8 len (| 0x80 for CAN FD, then u8 FD flags), len data bytes.
// send() packs as many frames as fit in one datagram (kMaxDatagram bytes) per sendmmsg entry.
#pragma once

#include <array>
#include <netinet/in.h>
#include <string>

#include "hal/can/can_port.hpp"

namespace keel::hal {

inline constexpr uint8_t kCannelloniVersion = 2;
inline constexpr uint8_t kCannelloniOpData = 0;
inline constexpr size_t kCannelloniHeader = 5;
inline constexpr size_t kCannelloniMaxDatagram = 1400;

// Codec (no sockets; unit-tested on its own). encode: frames -> one datagram; returns the
// bytes written and how many frames fit. decode: a datagram -> frames; false when the
// header is wrong or a frame runs past the end (frames before it are still returned).
size_t cannelloni_encode(std::span<const CanFrame> frames, uint8_t seq, std::span<uint8_t> out,
                         size_t& frames_used) noexcept;
struct CannelloniDecode {
  uint8_t seq = 0;
  size_t frames = 0;
  bool ok = false;
};
CannelloniDecode cannelloni_decode(std::span<const uint8_t> datagram, std::span<CanFrame> out) noexcept;

class CannelloniPort final : public CanPort {
 public:
  static constexpr size_t kBatch = 16;  // datagrams per recvmmsg/sendmmsg
  CannelloniPort(std::string host, uint16_t port, uint16_t local_port);
  ~CannelloniPort() override;
  CannelloniPort(const CannelloniPort&) = delete;
  CannelloniPort& operator=(const CannelloniPort&) = delete;

  bool open(const CanPortConfig& cfg, std::string& error) override;
  size_t receive(std::span<RxFrame> out) noexcept override;
  size_t send(std::span<const CanFrame> frames) noexcept override;
  [[nodiscard]] int poll_fd() const noexcept override { return fd_; }
  [[nodiscard]] const std::string& name() const noexcept override { return name_; }
  [[nodiscard]] bool fd_capable() const noexcept override { return fd_ok_; }
  [[nodiscard]] uint16_t local_port() const noexcept { return bound_port_; }

 private:
  struct Buffers;
  std::string host_;
  uint16_t port_;
  uint16_t local_port_;
  uint16_t bound_port_ = 0;
  std::string name_ = "cannelloni";
  int fd_ = -1;
  bool fd_ok_ = true;
  bool ts_ = false;
  bool error_frames_ = true;
  sockaddr_storage peer_{};
  uint32_t peer_len_ = 0;
  uint8_t tx_seq_ = 0;
  uint32_t last_ovfl_ = 0;
  bool rx_seq_valid_ = false;
  uint8_t rx_seq_next_ = 0;
  int64_t rx_last_ns_ = 0;                                  // receive time of the last datagram
  static constexpr int64_t kSeqResyncNs = 1'000'000'000;   // silence after which seq restarts
  std::vector<CanFilter> filters_;
  Buffers* buf_ = nullptr;
  // Frames of a datagram that did not fit in the caller's span, handed out next call.
  std::array<RxFrame, 288> pending_{};  // a 1400-byte datagram holds at most 280 frames
  size_t pending_n_ = 0;
  size_t pending_at_ = 0;
  size_t dgram_n_ = 0;   // datagrams from the last recvmmsg
  size_t dgram_at_ = 0;  // next one to decode
};

}  // namespace keel::hal
