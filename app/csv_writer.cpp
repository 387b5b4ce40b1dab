#include "app/csv_writer.hpp"

#include <cerrno>
#include <cstring>

#include "kernel/thread_name.hpp"

namespace keel::app {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

std::unique_ptr<CsvWriter> CsvWriter::open(const std::string& path, const kernel::OwnShip& own,
                                           int64_t interval_ns, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    error = path + ": cannot write (" + std::strerror(errno) + ")";
    return nullptr;
  }
  return std::unique_ptr<CsvWriter>(new CsvWriter(f, own, interval_ns));
}

CsvWriter::~CsvWriter() {
  std::string ignored;
  (void)close(ignored);
}

void CsvWriter::freeze() {
  std::fprintf(f_, "%s\n", kHeader);
  push(own_);  // the initial state (t = 0)
  next_ns_ = interval_ns_;
  thread_ = std::thread([this] {
    kernel::name_this_thread("keel-csv");
    run();
  });
}

void CsvWriter::push(const kernel::OwnShip& o) noexcept {
  while (!ring_.push(o)) {
    ++waits_;
    std::this_thread::yield();  // batch only: wait for the writer (see the header)
  }
  ++rows_;
}

void CsvWriter::emit(const kernel::TickContext& /*ctx*/) noexcept {
  if (own_.t_sample_ns + 1 < next_ns_) return;  // 1 ns slack against rounding of dt
  push(own_);
  next_ns_ += interval_ns_ > 0 ? interval_ns_ : 1;
  if (next_ns_ <= own_.t_sample_ns) next_ns_ = own_.t_sample_ns + (interval_ns_ > 0 ? interval_ns_ : 1);
}

void CsvWriter::run() {
  kernel::OwnShip o;
  for (;;) {
    const bool finishing = done_.load(std::memory_order_acquire);
    bool any = false;
    while (ring_.pop(o)) {
      any = true;
      const int n = std::fprintf(
          f_,
          "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,"
          "%.6g,%.6g,%.6f,%.9f,%.9f,%d,%d\n",
          static_cast<double>(o.t_sample_ns) * 1e-9, o.pos_ned_m[0], o.pos_ned_m[1], o.pos_ned_m[2],
          o.roll_rad / kDeg, o.pitch_rad / kDeg, o.heading_rad / kDeg, o.vel_body_mps[0], o.vel_body_mps[1],
          o.vel_body_mps[2], o.rate_body_rps[0] / kDeg, o.rate_body_rps[1] / kDeg, o.rate_body_rps[2] / kDeg,
          o.rudder_rad / kDeg, o.stern_planes_rad / kDeg, o.fairwater_planes_rad / kDeg, o.rpm, o.mbt_fwd_level,
          o.mbt_aft_level, o.buoyancy_n, o.weight_n, o.speed_mps, o.lat_deg, o.lon_deg, o.surfaced ? 1 : 0,
          o.fault ? 1 : 0);
      if (n < 0) write_error_.store(true);
    }
    if (finishing && !any) break;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

bool CsvWriter::close(std::string& error) {
  if (!f_) return true;
  done_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  const bool ok = std::fclose(f_) == 0 && !write_error_.load();
  f_ = nullptr;
  if (!ok) error = "CSV output: write error";
  return ok;
}

}  // namespace keel::app
