// DIS UDP transport (see udp_transport.hpp).
#include "net/dis/udp_transport.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "kernel/thread_name.hpp"

namespace keel::net::dis {

namespace {

sockaddr_in to_sockaddr(const Endpoint& e) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  a.sin_addr.s_addr = htonl(e.ipv4);
  return a;
}

int64_t mono_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string sys_error(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

bool parse_ipv4(const std::string& text, uint32_t& out) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  out = ntohl(a.s_addr);
  return true;
}

bool parse_endpoint(const std::string& text, Endpoint& out) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return false;
  uint32_t ip = 0;
  if (!parse_ipv4(text.substr(0, colon), ip)) return false;
  const std::string port = text.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return false;
  const unsigned long p = std::stoul(port);
  if (p == 0 || p > 65535) return false;
  out.ipv4 = ip;
  out.port = static_cast<uint16_t>(p);
  return true;
}

std::string format_endpoint(const Endpoint& e) {
  char b[32];
  std::snprintf(b, sizeof b, "%u.%u.%u.%u:%u", e.ipv4 >> 24, (e.ipv4 >> 16) & 0xFF, (e.ipv4 >> 8) & 0xFF,
                e.ipv4 & 0xFF, e.port);
  return b;
}

std::unique_ptr<UdpTransport> UdpTransport::open(const DisConfig& cfg, std::string& error) {
  std::unique_ptr<UdpTransport> t(new UdpTransport());
  t->cfg_ = cfg;
  const std::string where = "dis " + format_endpoint(cfg.listen) + " -> " + format_endpoint(cfg.destination);
  t->fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (t->fd_ < 0) {
    error = sys_error(where + ": socket");
    return nullptr;
  }
  const int one = 1;
  // Several simulators on one host may share the exercise port: with broadcast and multicast
  // each gets every datagram; with unicast only one does (a second `keel run` on the default
  // 127.0.0.1:3000 still starts instead of failing; give each instance its own dis.listen).
  if (setsockopt(t->fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) {
    error = sys_error(where + ": SO_REUSEADDR");
    return nullptr;
  }
  (void)setsockopt(t->fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);  // drop counter, best effort
  const int rcvbuf = 4 << 20;
  (void)setsockopt(t->fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  if (cfg.mode == TransportMode::kBroadcast &&
      setsockopt(t->fd_, SOL_SOCKET, SO_BROADCAST, &one, sizeof one) != 0) {
    error = sys_error(where + ": SO_BROADCAST");
    return nullptr;
  }
  const int ttl = cfg.ttl;
  if (cfg.mode == TransportMode::kMulticast) {
    const unsigned char mttl = cfg.ttl;
    const unsigned char loop = cfg.multicast_loop ? 1 : 0;
    in_addr ifa{};
    ifa.s_addr = htonl(cfg.interface_ipv4);
    if (setsockopt(t->fd_, IPPROTO_IP, IP_MULTICAST_TTL, &mttl, sizeof mttl) != 0 ||
        setsockopt(t->fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0 ||
        setsockopt(t->fd_, IPPROTO_IP, IP_MULTICAST_IF, &ifa, sizeof ifa) != 0) {
      error = sys_error(where + ": multicast options (dis.interface, dis.ttl)");
      return nullptr;
    }
  } else if (setsockopt(t->fd_, IPPROTO_IP, IP_TTL, &ttl, sizeof ttl) != 0) {
    error = sys_error(where + ": IP_TTL (dis.ttl)");
    return nullptr;
  }
  const sockaddr_in la = to_sockaddr(cfg.listen);
  if (::bind(t->fd_, reinterpret_cast<const sockaddr*>(&la), sizeof la) != 0) {
    error = sys_error(where + ": bind " + format_endpoint(cfg.listen) + " (dis.listen)");
    return nullptr;
  }
  if (cfg.mode == TransportMode::kMulticast) {
    ip_mreq m{};
    m.imr_multiaddr.s_addr = htonl(cfg.destination.ipv4);
    m.imr_interface.s_addr = htonl(cfg.interface_ipv4);
    if (setsockopt(t->fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0) {
      error = sys_error(where + ": join group " + format_endpoint(cfg.destination) + " (dis.address, dis.interface)");
      return nullptr;
    }
  }
  t->tx_wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  t->stop_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (t->tx_wake_fd_ < 0 || t->stop_fd_ < 0) {
    error = sys_error(where + ": eventfd");
    return nullptr;
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (getsockname(t->fd_, reinterpret_cast<sockaddr*>(&bound), &len) == 0) t->bound_port_ = ntohs(bound.sin_port);
  return t;
}

UdpTransport::~UdpTransport() {
  stop();
  for (const int f : {fd_, tx_wake_fd_, stop_fd_}) {
    if (f >= 0) ::close(f);
  }
}

void UdpTransport::start() {
  rx_thread_ = std::thread([this] {
    kernel::name_this_thread("keel-dis-rx");
    rx_loop();
  });
  tx_thread_ = std::thread([this] {
    kernel::name_this_thread("keel-dis-tx");
    tx_loop();
  });
}

void UdpTransport::stop() noexcept {
  stop_.store(true, std::memory_order_relaxed);
  if (stop_fd_ >= 0) {
    const uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(stop_fd_, &one, sizeof one);
  }
  if (rx_thread_.joinable()) rx_thread_.join();
  if (tx_thread_.joinable()) tx_thread_.join();
}

bool UdpTransport::send(std::span<const uint8_t> d) noexcept {
  if (d.size() > kMaxPduBytes) {
    tx_ring_drops_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  TxDatagram& slot = tx_scratch_;  // the kernel thread is the only producer
  slot.size = static_cast<uint32_t>(d.size());
  std::memcpy(slot.bytes.data(), d.data(), d.size());
  if (!tx_.push(slot)) {
    tx_ring_drops_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const uint64_t one = 1;  // wakes the send thread; never blocks (EFD_NONBLOCK)
  [[maybe_unused]] const ssize_t n = ::write(tx_wake_fd_, &one, sizeof one);
  return true;
}

void UdpTransport::rx_loop() noexcept {
  RxDatagram& d = rx_scratch_;
  std::array<uint8_t, kMaxPduBytes + 1> buf{};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(uint32_t))];
  uint32_t last_ovfl = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    std::array<pollfd, 2> p{{{fd_, POLLIN, 0}, {stop_fd_, POLLIN, 0}}};
    const int r = ::poll(p.data(), p.size(), -1);
    if (r <= 0 || (p[0].revents & POLLIN) == 0) continue;
    for (;;) {
      iovec iov{buf.data(), buf.size()};
      msghdr m{};
      m.msg_iov = &iov;
      m.msg_iovlen = 1;
      m.msg_control = control;
      m.msg_controllen = sizeof control;
      const ssize_t n = ::recvmsg(fd_, &m, MSG_DONTWAIT | MSG_TRUNC);
      if (n < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
          rx_errors_.fetch_add(1, std::memory_order_relaxed);
          last_errno_.store(errno, std::memory_order_relaxed);
        }
        break;
      }
      for (cmsghdr* c = CMSG_FIRSTHDR(&m); c; c = CMSG_NXTHDR(&m, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
          uint32_t ovfl;
          std::memcpy(&ovfl, CMSG_DATA(c), sizeof ovfl);
          rx_socket_drops_.fetch_add(ovfl - last_ovfl, std::memory_order_relaxed);
          last_ovfl = ovfl;
        }
      }
      rx_datagrams_.fetch_add(1, std::memory_order_relaxed);
      if (static_cast<size_t>(n) > kMaxPduBytes) {
        rx_oversize_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      d.rx_time_ns = mono_ns();
      d.size = static_cast<uint32_t>(n);
      std::memcpy(d.bytes.data(), buf.data(), static_cast<size_t>(n));
      if (!rx_.push(d)) rx_ring_drops_.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

void UdpTransport::tx_loop() noexcept {
  TxDatagram& d = tx_out_;
  const sockaddr_in to = to_sockaddr(cfg_.destination);
  while (!stop_.load(std::memory_order_relaxed)) {
    std::array<pollfd, 2> p{{{tx_wake_fd_, POLLIN, 0}, {stop_fd_, POLLIN, 0}}};
    (void)::poll(p.data(), p.size(), -1);
    uint64_t v = 0;
    [[maybe_unused]] const ssize_t r = ::read(tx_wake_fd_, &v, sizeof v);  // reset (non-blocking)
    while (tx_.pop(d)) {
      note_tx(::sendto(fd_, d.bytes.data(), d.size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof to));
    }
  }
  while (tx_.pop(d)) {  // flush what the kernel queued before the stop
    note_tx(::sendto(fd_, d.bytes.data(), d.size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof to));
  }
}

// A failed send (EACCES, ENETUNREACH, EHOSTUNREACH, ENOBUFS...) loses that datagram only: it
// is counted, the alarm is raised, and the thread goes on with the next one (never retries,
// never blocks: MSG_DONTWAIT). The next datagram sent clears the alarm.
void UdpTransport::note_tx(ssize_t n) noexcept {
  if (n < 0) {
    const int e = errno;
    tx_errors_.fetch_add(1, std::memory_order_relaxed);
    last_errno_.store(e, std::memory_order_relaxed);
    if (alarms_ != nullptr) {
      alarms_->dis_send_errno.store(e, std::memory_order_relaxed);
      if ((alarms_->bits.fetch_or(kernel::kIoAlarmDisSend, std::memory_order_relaxed) & kernel::kIoAlarmDisSend) == 0) {
        alarms_->dis_send_failures.fetch_add(1, std::memory_order_relaxed);
      }
    }
    return;
  }
  tx_datagrams_.fetch_add(1, std::memory_order_relaxed);
  if (alarms_ != nullptr && alarms_->has(kernel::kIoAlarmDisSend)) {
    alarms_->bits.fetch_and(~static_cast<uint32_t>(kernel::kIoAlarmDisSend), std::memory_order_relaxed);
  }
}

TransportStats UdpTransport::stats() const noexcept {
  TransportStats s;
  s.rx_datagrams = rx_datagrams_.load(std::memory_order_relaxed);
  s.rx_ring_drops = rx_ring_drops_.load(std::memory_order_relaxed);
  s.rx_oversize = rx_oversize_.load(std::memory_order_relaxed);
  s.rx_socket_drops = rx_socket_drops_.load(std::memory_order_relaxed);
  s.rx_errors = rx_errors_.load(std::memory_order_relaxed);
  s.tx_datagrams = tx_datagrams_.load(std::memory_order_relaxed);
  s.tx_ring_drops = tx_ring_drops_.load(std::memory_order_relaxed);
  s.tx_errors = tx_errors_.load(std::memory_order_relaxed);
  s.last_errno = last_errno_.load(std::memory_order_relaxed);
  return s;
}

void DisRxSource::poll(uint64_t /*tick*/, int64_t /*sim_time_ns*/, kernel::InputBatch& batch) noexcept {
  for (uint32_t n = 0; n < max_; ++n) {
    const RxDatagram* d = t_.peek_rx();
    if (!d) return;
    const Status s = batch.push(kernel::InputKind::kDisPdu, 0, d->rx_time_ns,
                                std::span<const uint8_t>(d->bytes.data(), d->size));
    if (s == Status::kFull) return;  // keep it for the next tick
    t_.pop_rx();
  }
}

}  // namespace keel::net::dis
