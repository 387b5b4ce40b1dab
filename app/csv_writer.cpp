#include "app/csv_writer.hpp"

#include <cerrno>
#include <cstring>

#include "kernel/thread_name.hpp"

namespace keel::app {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

constexpr const char* kAxes[6] = {"X", "Y", "Z", "K", "M", "N"};
constexpr const char* kUnits[6] = {"N", "N", "N", "Nm", "Nm", "Nm"};
constexpr const char* kParts[7] = {"hull", "rigid_body", "cross_flow", "control",
                                   "propulsion", "restoring", "surface"};

}  // namespace

std::string CsvWriter::forces_header() {
  std::string h;
  for (int i = 0; i < 6; ++i) h += std::string(i ? "," : "") + kAxes[i] + "_" + kUnits[i];
  for (const char* part : kParts) {
    for (int i = 0; i < 6; ++i) h += std::string(",") + kAxes[i] + "_" + part + "_" + kUnits[i];
  }
  return h;
}

std::unique_ptr<CsvWriter> CsvWriter::open(const std::string& path, const kernel::OwnShip& own,
                                           int64_t interval_ns, std::string& error,
                                           const kernel::Vehicle* forces) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    error = path + ": cannot write (" + std::strerror(errno) + ")";
    return nullptr;
  }
  auto w = std::unique_ptr<CsvWriter>(new CsvWriter(f, own, interval_ns));
  if (forces != nullptr) {
    w->forces_ = forces;
    w->force_ring_ = std::make_unique<kernel::SpscRing<ForceRow, 4096>>();
  }
  return w;
}

CsvWriter::~CsvWriter() {
  std::string ignored;
  (void)close(ignored);
}

void CsvWriter::freeze() {
  if (forces_ != nullptr) {
    std::fprintf(f_, "%s,%s\n", kHeader, forces_header().c_str());
  } else {
    std::fprintf(f_, "%s\n", kHeader);
  }
  push(own_);  // the initial state (t = 0)
  schedule_.start(0);
  thread_ = std::thread([this] {
    kernel::name_this_thread("keel-csv");
    run();
  });
}

void CsvWriter::push(const kernel::OwnShip& o) noexcept {
  // The force row first: the writer, having popped a state row, finds its forces there.
  if (forces_ != nullptr) {
    const dynamics::ForceParts fp = forces_->model().force_parts(forces_->state());
    const dynamics::Vec6 parts[7] = {fp.hull,       fp.rigid_body, fp.cross_flow, fp.control,
                                     fp.propulsion, fp.restoring,  fp.surface};
    ForceRow row{};
    const dynamics::Vec6 total = fp.total();
    for (int i = 0; i < 6; ++i) row[static_cast<size_t>(i)] = total[i];
    for (size_t k = 0; k < 7; ++k) {
      for (int i = 0; i < 6; ++i) row[6 + 6 * k + static_cast<size_t>(i)] = parts[k][i];
    }
    while (!force_ring_->push(row)) {
      ++waits_;
      std::this_thread::yield();
    }
  }
  while (!ring_.push(o)) {
    ++waits_;
    std::this_thread::yield();  // batch only: wait for the writer (see the header)
  }
  ++rows_;
}

void CsvWriter::emit(const kernel::TickContext& /*ctx*/) noexcept {
  if (!schedule_.due(own_.t_sample_ns)) return;
  push(own_);
}

void CsvWriter::run() {
  kernel::OwnShip o;
  ForceRow fr{};
  for (;;) {
    const bool finishing = done_.load(std::memory_order_acquire);
    bool any = false;
    while (ring_.pop(o)) {
      any = true;
      const int n = std::fprintf(
          f_,
          "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,"
          "%.6g,%.6g,%.6f,%.9f,%.9f,%d,%d",
          static_cast<double>(o.t_sample_ns) * 1e-9, o.pos_ned_m[0], o.pos_ned_m[1], o.pos_ned_m[2],
          o.roll_rad / kDeg, o.pitch_rad / kDeg, o.heading_rad / kDeg, o.vel_body_mps[0], o.vel_body_mps[1],
          o.vel_body_mps[2], o.rate_body_rps[0] / kDeg, o.rate_body_rps[1] / kDeg, o.rate_body_rps[2] / kDeg,
          o.rudder_rad / kDeg, o.stern_planes_rad / kDeg, o.fairwater_planes_rad / kDeg, o.rpm, o.mbt_fwd_level,
          o.mbt_aft_level, o.buoyancy_n, o.weight_n, o.speed_mps, o.lat_deg, o.lon_deg, o.surfaced ? 1 : 0,
          o.fault ? 1 : 0);
      if (n < 0) write_error_.store(true);
      if (forces_ != nullptr) {
        while (!force_ring_->pop(fr)) std::this_thread::yield();  // pushed before the state row
        for (const double v : fr) {
          if (std::fprintf(f_, ",%.10g", v) < 0) write_error_.store(true);
        }
      }
      if (std::fputc('\n', f_) == EOF) write_error_.store(true);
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
