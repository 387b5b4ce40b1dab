#include "hal/can/cannelloni_port.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace keel::hal {
namespace {

constexpr uint32_t kEff = 0x80000000U;
constexpr uint32_t kRtr = 0x40000000U;
constexpr uint32_t kErr = 0x20000000U;
constexpr uint8_t kFdMark = 0x80;
constexpr uint8_t kFdBrs = 0x01;  // CANFD_BRS
constexpr uint8_t kFdEsi = 0x02;  // CANFD_ESI

size_t frame_bytes(const CanFrame& f) noexcept {
  const size_t data = f.remote() ? 0 : f.len;
  return 5 + (f.fd() ? 1 : 0) + data;
}

}  // namespace

size_t cannelloni_encode(std::span<const CanFrame> frames, uint8_t seq, std::span<uint8_t> out,
                         size_t& frames_used) noexcept {
  frames_used = 0;
  if (out.size() < kCannelloniHeader) return 0;
  size_t at = kCannelloniHeader;
  for (const CanFrame& f : frames) {
    const size_t need = frame_bytes(f);
    if (at + need > out.size()) break;
    uint32_t id = f.id;
    if (f.error()) {
      id = (f.id & kCanEffMask) | kErr;
    } else {
      if (f.extended()) id |= kEff;
      if (f.remote()) id |= kRtr;
    }
    out[at++] = static_cast<uint8_t>(id >> 24);
    out[at++] = static_cast<uint8_t>(id >> 16);
    out[at++] = static_cast<uint8_t>(id >> 8);
    out[at++] = static_cast<uint8_t>(id);
    out[at++] = static_cast<uint8_t>(f.len | (f.fd() ? kFdMark : 0));
    if (f.fd()) {
      out[at++] = static_cast<uint8_t>(((f.flags & kCanBrs) ? kFdBrs : 0) |
                                       ((f.flags & kCanEsi) ? kFdEsi : 0));
    }
    if (!f.remote()) {
      for (size_t i = 0; i < f.len; ++i) out[at++] = f.data[i];
    }
    ++frames_used;
  }
  out[0] = kCannelloniVersion;
  out[1] = kCannelloniOpData;
  out[2] = seq;
  out[3] = static_cast<uint8_t>(frames_used >> 8);
  out[4] = static_cast<uint8_t>(frames_used);
  return at;
}

CannelloniDecode cannelloni_decode(std::span<const uint8_t> d, std::span<CanFrame> out) noexcept {
  CannelloniDecode r;
  if (d.size() < kCannelloniHeader || d[0] != kCannelloniVersion || d[1] != kCannelloniOpData) {
    return r;
  }
  r.seq = d[2];
  const size_t count = static_cast<size_t>(d[3]) << 8 | d[4];
  size_t at = kCannelloniHeader;
  for (size_t i = 0; i < count; ++i) {
    if (at + 5 > d.size() || r.frames >= out.size()) return r;
    const uint32_t id = static_cast<uint32_t>(d[at]) << 24 | static_cast<uint32_t>(d[at + 1]) << 16 |
                        static_cast<uint32_t>(d[at + 2]) << 8 | d[at + 3];
    const uint8_t len_byte = d[at + 4];
    at += 5;
    CanFrame f;
    const bool fd = (len_byte & kFdMark) != 0;
    f.len = static_cast<uint8_t>(len_byte & 0x7F);
    if (fd) {
      if (at >= d.size()) return r;
      const uint8_t fl = d[at++];
      f.flags = static_cast<uint8_t>(kCanFd | ((fl & kFdBrs) ? kCanBrs : 0) | ((fl & kFdEsi) ? kCanEsi : 0));
    }
    if ((id & kErr) != 0) {
      f.flags |= kCanError;
      f.id = id & kCanEffMask;
    } else if ((id & kEff) != 0) {
      f.flags |= kCanExtended;
      f.id = id & kCanEffMask;
    } else {
      f.id = id & kCanSffMask;
    }
    const bool rtr = (id & kRtr) != 0 && !fd && (id & kErr) == 0;
    if (rtr) f.flags |= kCanRemote;
    if (f.len > (fd ? kCanFdMaxLen : kCanMaxLen)) return r;
    if (!rtr) {
      if (at + f.len > d.size()) return r;
      for (size_t k = 0; k < f.len; ++k) f.data[k] = d[at + k];
      at += f.len;
    }
    if (!valid(f)) return r;
    out[r.frames++] = f;
  }
  r.ok = at == d.size();
  return r;
}

struct CannelloniPort::Buffers {
  std::array<std::array<uint8_t, 2048>, kBatch> rx{};
  std::array<iovec, kBatch> rx_iov{};
  std::array<mmsghdr, kBatch> rx_msgs{};
  std::array<sockaddr_storage, kBatch> rx_from{};
  std::array<std::array<unsigned char, 64>, kBatch> rx_ctrl{};
  std::array<std::array<uint8_t, kCannelloniMaxDatagram>, kBatch> tx{};
  std::array<iovec, kBatch> tx_iov{};
  std::array<mmsghdr, kBatch> tx_msgs{};
  std::array<size_t, kBatch> tx_frames{};
  std::array<CanFrame, 288> decoded{};
};

CannelloniPort::CannelloniPort(std::string host, uint16_t port, uint16_t local_port)
    : host_(std::move(host)), port_(port), local_port_(local_port), buf_(new Buffers()) {}

CannelloniPort::~CannelloniPort() {
  if (fd_ >= 0) ::close(fd_);
  delete buf_;
}

bool CannelloniPort::open(const CanPortConfig& cfg, std::string& error) {
  const std::string where = "cannelloni:" + host_ + ":" + std::to_string(port_);
  addrinfo hints{};
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* res = nullptr;
  const std::string port_s = std::to_string(port_);
  if (int rc = ::getaddrinfo(host_.c_str(), port_s.c_str(), &hints, &res); rc != 0 || res == nullptr) {
    error = where + ": cannot resolve '" + host_ + "': " + gai_strerror(rc);
    return false;
  }
  std::memcpy(&peer_, res->ai_addr, res->ai_addrlen);
  peer_len_ = static_cast<uint32_t>(res->ai_addrlen);
  const int family = res->ai_family;
  ::freeaddrinfo(res);

  fd_ = ::socket(family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error = where + ": socket: " + std::strerror(errno);
    return false;
  }
  sockaddr_storage local{};
  socklen_t local_len = 0;
  if (family == AF_INET) {
    sockaddr_in a{};
    const auto* p = reinterpret_cast<const sockaddr_in*>(&peer_);
    a.sin_family = AF_INET;
    a.sin_port = htons(local_port_);
    const bool loop = (ntohl(p->sin_addr.s_addr) >> 24) == 127;
    a.sin_addr.s_addr = loop ? htonl(INADDR_LOOPBACK) : htonl(INADDR_ANY);
    std::memcpy(&local, &a, sizeof a);
    local_len = sizeof a;
  } else {
    sockaddr_in6 a{};
    const auto* p = reinterpret_cast<const sockaddr_in6*>(&peer_);
    a.sin6_family = AF_INET6;
    a.sin6_port = htons(local_port_);
    a.sin6_addr = IN6_IS_ADDR_LOOPBACK(&p->sin6_addr) ? in6addr_loopback : in6addr_any;
    std::memcpy(&local, &a, sizeof a);
    local_len = sizeof a;
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&local), local_len) < 0) {
    error = where + ": bind to local port " + std::to_string(local_port_) + ": " + std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &local_len) == 0) {
    bound_port_ = family == AF_INET ? ntohs(reinterpret_cast<sockaddr_in*>(&local)->sin_port)
                                    : ntohs(reinterpret_cast<sockaddr_in6*>(&local)->sin6_port);
  }
  if (cfg.timestamps) {
    const int on = 1;
    ts_ = ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0;
  }
  {
    const int on = 1;
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);  // datagrams the OS dropped
  }
  if (cfg.rcvbuf_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &cfg.rcvbuf_bytes, sizeof cfg.rcvbuf_bytes) != 0) {
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &cfg.rcvbuf_bytes, sizeof cfg.rcvbuf_bytes);
  }
  if (cfg.sndbuf_bytes > 0) {
    (void)::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &cfg.sndbuf_bytes, sizeof cfg.sndbuf_bytes);
  }
  fd_ok_ = cfg.fd;
  error_frames_ = cfg.error_frames;
  filters_ = cfg.filters;
  name_ = "cannelloni";
  for (size_t i = 0; i < kBatch; ++i) {
    buf_->rx_iov[i] = {buf_->rx[i].data(), buf_->rx[i].size()};
    buf_->tx_iov[i] = {buf_->tx[i].data(), 0};
  }
  return true;
}

size_t CannelloniPort::receive(std::span<RxFrame> out) noexcept {
  size_t got = 0;
  while (got < out.size()) {
    if (pending_at_ < pending_n_) {
      out[got++] = pending_[pending_at_++];
      continue;
    }
    if (dgram_at_ >= dgram_n_) {
      for (size_t i = 0; i < kBatch; ++i) {
        msghdr& h = buf_->rx_msgs[i].msg_hdr;
        h = msghdr{};
        h.msg_name = &buf_->rx_from[i];
        h.msg_namelen = sizeof(sockaddr_storage);
        h.msg_iov = &buf_->rx_iov[i];
        h.msg_iovlen = 1;
        h.msg_control = buf_->rx_ctrl[i].data();
        h.msg_controllen = buf_->rx_ctrl[i].size();
      }
      const int n = fd_ < 0 ? -1 : ::recvmmsg(fd_, buf_->rx_msgs.data(), kBatch, MSG_DONTWAIT, nullptr);
      if (n <= 0) break;
      dgram_n_ = static_cast<size_t>(n);
      dgram_at_ = 0;
    }
    const size_t i = dgram_at_++;
    const mmsghdr& m = buf_->rx_msgs[i];
    // Only the configured peer may speak (address and port).
    bool from_peer = false;
    const auto& from = buf_->rx_from[i];
    if (from.ss_family == AF_INET && peer_.ss_family == AF_INET) {
      const auto* a = reinterpret_cast<const sockaddr_in*>(&from);
      const auto* b = reinterpret_cast<const sockaddr_in*>(&peer_);
      from_peer = a->sin_addr.s_addr == b->sin_addr.s_addr && a->sin_port == b->sin_port;
    } else if (from.ss_family == AF_INET6 && peer_.ss_family == AF_INET6) {
      const auto* a = reinterpret_cast<const sockaddr_in6*>(&from);
      const auto* b = reinterpret_cast<const sockaddr_in6*>(&peer_);
      from_peer = std::memcmp(&a->sin6_addr, &b->sin6_addr, sizeof a->sin6_addr) == 0 &&
                  a->sin6_port == b->sin6_port;
    }
    if (!from_peer) {
      counters_.rx_foreign.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    int64_t t = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&m.msg_hdr); c != nullptr;
         c = CMSG_NXTHDR(const_cast<msghdr*>(&m.msg_hdr), c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        t = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
      } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t ovfl = 0;
        std::memcpy(&ovfl, CMSG_DATA(c), sizeof ovfl);
        if (ovfl != last_ovfl_) {
          counters_.rx_os_dropped.fetch_add(ovfl - last_ovfl_, std::memory_order_relaxed);
          last_ovfl_ = ovfl;
        }
      }
    }
    if (t == 0) t = can_wall_time_ns();
    const CannelloniDecode d =
        cannelloni_decode({buf_->rx[i].data(), m.msg_len}, {buf_->decoded.data(), buf_->decoded.size()});
    if (!d.ok) counters_.rx_malformed.fetch_add(1, std::memory_order_relaxed);
    if (d.frames == 0 && !d.ok) continue;
    // A datagram after kSeqResyncNs of silence starts a new sequence: a restarted peer (or
    // gateway) counts from its own start, and what a gone peer never sent is no gap.
    if (rx_seq_valid_ && d.seq != rx_seq_next_ && t - rx_last_ns_ < kSeqResyncNs) {
      counters_.rx_seq_gaps.fetch_add(static_cast<uint8_t>(d.seq - rx_seq_next_), std::memory_order_relaxed);
    }
    rx_last_ns_ = t;
    rx_seq_valid_ = true;
    rx_seq_next_ = static_cast<uint8_t>(d.seq + 1);
    pending_n_ = 0;
    pending_at_ = 0;
    for (size_t k = 0; k < d.frames; ++k) {
      CanFrame& f = buf_->decoded[k];
      if (f.error()) {
        // The peer's bus as the peer reports it: advisory (issue 15, item 11).
        note_remote_error_frame(f);
        f.flags = static_cast<uint8_t>(f.flags | kCanBridged);
        if (!error_frames_) continue;
      } else {
        if (!accept(filters_, f)) {
          counters_.rx_filtered.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        if (f.fd() && !fd_ok_) {
          counters_.rx_malformed.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        counters_.rx_frames.fetch_add(1, std::memory_order_relaxed);
        note_traffic();
      }
      pending_[pending_n_++] = RxFrame{f, t};
    }
  }
  return got;
}

size_t CannelloniPort::send(std::span<const CanFrame> frames) noexcept {
  if (fd_ < 0) return 0;
  size_t done = 0;
  while (done < frames.size()) {
    size_t staged = 0;
    size_t at = done;
    while (staged < kBatch && at < frames.size()) {
      size_t used = 0;
      const size_t n = cannelloni_encode(frames.subspan(at), tx_seq_, buf_->tx[staged], used);
      if (used == 0) {  // cannot happen for valid frames (a 64-byte FD frame is 70 bytes)
        counters_.tx_errors.fetch_add(1, std::memory_order_relaxed);
        ++at;
        if (staged == 0) ++done;
        continue;
      }
      ++tx_seq_;
      buf_->tx_iov[staged].iov_len = n;
      buf_->tx_frames[staged] = used;
      msghdr& h = buf_->tx_msgs[staged].msg_hdr;
      h = msghdr{};
      h.msg_name = &peer_;
      h.msg_namelen = peer_len_;
      h.msg_iov = &buf_->tx_iov[staged];
      h.msg_iovlen = 1;
      at += used;
      ++staged;
    }
    if (staged == 0) break;
    const int n = ::sendmmsg(fd_, buf_->tx_msgs.data(), static_cast<unsigned>(staged), MSG_DONTWAIT);
    const size_t sent = n > 0 ? static_cast<size_t>(n) : 0;
    for (size_t i = 0; i < sent; ++i) {
      done += buf_->tx_frames[i];
      counters_.tx_frames.fetch_add(buf_->tx_frames[i], std::memory_order_relaxed);
    }
    if (sent == staged) continue;
    // The unsent datagrams consumed sequence numbers: rewind so the peer sees no gap.
    tx_seq_ = static_cast<uint8_t>(tx_seq_ - (staged - sent));
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != ENOBUFS && errno != EINTR) {
      // ECONNREFUSED, ENETUNREACH...: this datagram is lost (as on a bus nobody listens
      // to); drop its frames, count it, go on with the rest.
      counters_.tx_errors.fetch_add(1, std::memory_order_relaxed);
      done += buf_->tx_frames[0];
      continue;
    }
    counters_.tx_queue_full.fetch_add(1, std::memory_order_relaxed);
    return done;
  }
  return done;
}

}  // namespace keel::hal
