#include "hal/can/can_bus.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "hal/can/candump.hpp"
#include "kernel/thread_name.hpp"

namespace keel::hal {
namespace {

int64_t mono_ms() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000 + ts.tv_nsec / 1'000'000;
}

}  // namespace

const char* tx_policy_name(TxFullPolicy p) noexcept {
  switch (p) {
    case TxFullPolicy::kReplaceSameId: return "replace_same_id";
    case TxFullPolicy::kDropOldest: return "drop_oldest";
    case TxFullPolicy::kDropNewest: return "drop_newest";
  }
  return "?";
}

CanBus::CanBus(std::unique_ptr<CanPort> port, CanBusConfig cfg)
    : port_(std::move(port)), cfg_(std::move(cfg)) {}

CanBus::~CanBus() {
  stop();
  if (event_fd_ >= 0) ::close(event_fd_);
}

bool CanBus::open(std::string& error) {
  if (!port_->open(cfg_.port, error)) return false;
  event_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (event_fd_ < 0) {
    error = port_->name() + ": eventfd: " + std::strerror(errno);
    return false;
  }
  if (!cfg_.log_path.empty()) {
    log_ = std::fopen(cfg_.log_path.c_str(), "w");
    if (log_ == nullptr) {
      error = cfg_.log_path + ": cannot write the CAN log: " + std::strerror(errno);
      return false;
    }
    std::setvbuf(log_, nullptr, _IOFBF, 1 << 16);
  }
  return true;
}

void CanBus::start() {
  if (io_.joinable()) return;
  stop_.store(false);
  io_ = std::thread([this] {
    kernel::name_this_thread("keel-can-io");
    io_loop();
  });
}

void CanBus::stop() {
  if (io_.joinable()) {
    stop_.store(true);
    const uint64_t one = 1;
    (void)!::write(event_fd_, &one, sizeof one);
    io_.join();
  }
  if (log_ != nullptr) {
    std::fclose(log_);
    log_ = nullptr;
  }
}

void CanBus::poll(uint64_t /*tick*/, int64_t /*sim_time_ns*/, kernel::InputBatch& batch) noexcept {
  std::array<uint8_t, kCanWireMax> wire{};
  for (uint32_t n = 0; n < cfg_.max_frames_per_tick; ++n) {
    const RxFrame* r = rx_.peek();
    if (r == nullptr) return;
    const size_t len = to_wire(r->frame, wire);
    if (batch.push(kernel::InputKind::kCanFrame, cfg_.channel, r->rx_time_ns,
                   {wire.data(), len}) == Status::kFull) {
      return;  // stays in the ring for the next tick
    }
    rx_.drop_front();
  }
}

bool CanBus::transmit(const CanFrame& f) noexcept {
  if (!tx_.push(f)) {
    counters_.tx_ring_dropped.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  queued_since_flush_ = true;
  return true;
}

void CanBus::flush() noexcept {
  if (!queued_since_flush_ || event_fd_ < 0) return;
  queued_since_flush_ = false;
  const uint64_t one = 1;
  // Non-blocking eventfd: at worst EAGAIN when the counter is saturated (then it is awake).
  (void)!::write(event_fd_, &one, sizeof one);
}

void CanBus::log_frame(int64_t t_ns, const CanFrame& f) noexcept {
  if (log_ == nullptr) return;
  char line[kCandumpLineMax];
  const size_t n = format_candump_line(t_ns, port_->name(), f, line);
  if (n == 0 || std::fwrite(line, 1, n, log_) != n) {
    counters_.log_errors.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  counters_.log_lines.fetch_add(1, std::memory_order_relaxed);
}

void CanBus::io_receive() noexcept {
  // Bounded: at most 32 batches per wake-up, then the transmit side gets its turn.
  for (int round = 0; round < 32; ++round) {
    const size_t n = port_->receive(rx_scratch_);
    for (size_t i = 0; i < n; ++i) {
      log_frame(rx_scratch_[i].rx_time_ns, rx_scratch_[i].frame);
      if (!rx_.push(rx_scratch_[i])) counters_.rx_ring_dropped.fetch_add(1, std::memory_order_relaxed);
    }
    if (n < rx_scratch_.size()) return;
  }
}

void CanBus::enqueue_pending(const CanFrame& f) noexcept {
  if (pending_n_ < kPendingMax) {
    pending_[pending_n_++] = f;
    return;
  }
  switch (cfg_.tx_policy) {
    case TxFullPolicy::kReplaceSameId:
      for (size_t i = 0; i < pending_n_; ++i) {
        if (pending_[i].id == f.id && pending_[i].flags == f.flags) {
          pending_[i] = f;
          counters_.tx_replaced.fetch_add(1, std::memory_order_relaxed);
          return;
        }
      }
      [[fallthrough]];
    case TxFullPolicy::kDropOldest:
      std::memmove(&pending_[0], &pending_[1], (pending_n_ - 1) * sizeof(CanFrame));
      pending_[pending_n_ - 1] = f;
      counters_.tx_dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    case TxFullPolicy::kDropNewest:
      counters_.tx_dropped.fetch_add(1, std::memory_order_relaxed);
      return;
  }
}

void CanBus::io_transmit(int64_t now_ms) noexcept {
  CanFrame f;
  while (tx_.pop(f)) enqueue_pending(f);
  if (pending_n_ == 0) {
    pending_size_.store(0, std::memory_order_relaxed);
    return;
  }
  size_t budget = pending_n_;
  if (port_->state() == BusState::kBusOff) {
    if (bus_off_since_ms_ < 0) {
      bus_off_since_ms_ = now_ms;
      last_probe_ms_ = now_ms;
    }
    if (now_ms - last_probe_ms_ < static_cast<int64_t>(cfg_.restart_ms)) {
      pending_size_.store(pending_n_, std::memory_order_relaxed);
      return;
    }
    last_probe_ms_ = now_ms;
    counters_.restart_requests.fetch_add(1, std::memory_order_relaxed);
    if (!port_->restart()) budget = 1;  // probe with one frame
  } else {
    bus_off_since_ms_ = -1;
  }
  const size_t sent = port_->send({pending_.data(), budget});
  if (sent > 0) {
    const int64_t t = can_wall_time_ns();
    for (size_t i = 0; i < sent; ++i) log_frame(t, pending_[i]);
    std::memmove(&pending_[0], &pending_[sent], (pending_n_ - sent) * sizeof(CanFrame));
    pending_n_ -= sent;
  }
  pending_size_.store(pending_n_, std::memory_order_relaxed);
}

void CanBus::io_loop() noexcept {
  const int pfd = port_->poll_fd();
  while (!stop_.load(std::memory_order_relaxed)) {
    pollfd fds[2]{};
    fds[0].fd = event_fd_;
    fds[0].events = POLLIN;
    nfds_t nfds = 1;
    if (pfd >= 0) {
      fds[1].fd = pfd;
      fds[1].events = static_cast<short>(POLLIN | (pending_n_ > 0 ? POLLOUT : 0));
      nfds = 2;
    }
    // Without a descriptor (in-process bus) or with frames waiting, wake every millisecond.
    const int timeout_ms = (pfd < 0 || pending_n_ > 0) ? 1 : 100;
    (void)::poll(fds, nfds, timeout_ms);
    if ((fds[0].revents & POLLIN) != 0) {
      uint64_t v = 0;
      (void)!::read(event_fd_, &v, sizeof v);
      counters_.wakeups.fetch_add(1, std::memory_order_relaxed);
    }
    const int64_t now = mono_ms();
    io_receive();
    io_transmit(now);
    if (log_ != nullptr && now - last_flush_ms_ >= 200) {
      std::fflush(log_);
      last_flush_ms_ = now;
    }
  }
  // Drain what the kernel queued before stopping (bounded: a few attempts).
  for (int i = 0; i < 20 && (pending_n_ > 0 || tx_.size() > 0); ++i) {
    io_transmit(mono_ms());
    if (pending_n_ > 0) ::usleep(1000);
  }
  io_receive();
  if (log_ != nullptr) std::fflush(log_);
}

}  // namespace keel::hal
