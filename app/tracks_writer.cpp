#include "app/tracks_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "kernel/thread_name.hpp"
#include "kernel/weapons/readout.hpp"
#include "kernel/weapons/weapons.hpp"

namespace keel::app {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A marking as CSV cell text: printable ASCII only (it came from the wire or a scenario
// file); a comma, quote or anything else becomes '_', so the cell needs no quoting.
void clean_marking(const std::array<char, 12>& in, char (&out)[13]) {
  size_t n = 0;
  for (; n < in.size() && in[n] != '\0'; ++n) {
    const char c = in[n];
    out[n] = (c > ' ' && c < 0x7f && c != ',' && c != '"') ? c : '_';
  }
  out[n] = '\0';
}

}  // namespace

std::unique_ptr<TracksWriter> TracksWriter::open(const std::string& path, const kernel::OwnShip& own,
                                                 const kernel::weapons::WeaponsComponent* weapons,
                                                 const kernel::ContactList* contacts, int64_t interval_ns,
                                                 std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    error = path + ": cannot write (" + std::strerror(errno) + ")";
    return nullptr;
  }
  return std::unique_ptr<TracksWriter>(new TracksWriter(f, own, weapons, contacts, interval_ns));
}

TracksWriter::~TracksWriter() {
  std::string ignored;
  (void)close(ignored);
}

void TracksWriter::freeze() {
  std::fprintf(f_, "%s\n", kHeader);
  sample(own_.t_sample_ns);
  schedule_.start(own_.t_sample_ns);
  thread_ = std::thread([this] {
    kernel::name_this_thread("keel-tracks");
    run();
  });
}

void TracksWriter::push(const Row& r) noexcept {
  while (!ring_.push(r)) {
    ++waits_;
    std::this_thread::yield();  // batch only: wait for the writer (see the header)
  }
  ++rows_;
}

void TracksWriter::sample(int64_t t_ns) noexcept {
  if (weapons_ != nullptr) {
    for (const auto& w : weapons_->pool()) {
      if (!w.active) continue;
      Row r;
      r.t_ns = t_ns;
      r.site = w.id.site;
      r.application = w.id.application;
      r.entity = w.id.entity;
      r.kind = static_cast<uint8_t>(w.kind);
      r.north_m = w.north_m;
      r.east_m = w.east_m;
      r.depth_m = -w.up_m;
      r.heading_rad = w.heading_rad;
      r.speed_mps = w.speed_mps;
      push(r);
    }
  }
  if (contacts_ != nullptr) {
    kernel::Contact c;
    const size_t n = contacts_->contact_count();
    for (size_t i = 0; i < n; ++i) {
      if (!contacts_->contact(i, c)) continue;
      Row r;
      r.t_ns = t_ns;
      r.site = c.site;
      r.application = c.application;
      r.entity = c.entity;
      r.kind = 0;
      r.destroyed = c.destroyed;
      r.marking = c.marking;
      r.north_m = c.pos_ned_m[0];
      r.east_m = c.pos_ned_m[1];
      r.depth_m = c.pos_ned_m[2];
      r.heading_rad = std::atan2(c.vel_ned_mps[1], c.vel_ned_mps[0]);
      r.speed_mps = std::hypot(c.vel_ned_mps[0], c.vel_ned_mps[1]);
      push(r);
    }
  }
}

void TracksWriter::emit(const kernel::TickContext& /*ctx*/) noexcept {
  if (!schedule_.due(own_.t_sample_ns)) return;
  sample(own_.t_sample_ns);
}

void TracksWriter::run() {
  Row r;
  char marking[13];
  for (;;) {
    const bool finishing = done_.load(std::memory_order_acquire);
    bool any = false;
    while (ring_.pop(r)) {
      any = true;
      clean_marking(r.marking, marking);
      const std::string_view kind =
          r.kind == 0 ? std::string_view("contact")
                      : kernel::weapons::kWeaponKindNames[r.kind < kernel::weapons::kWeaponKinds ? r.kind : 0];
      double hdg = r.heading_rad / kDeg;
      if (hdg < 0) hdg += 360.0;
      const int n = std::fprintf(f_, "%.3f,%u:%u:%u,%.*s,%s,%.3f,%.3f,%.3f,%.2f,%.3f,%d\n",
                                 static_cast<double>(r.t_ns) * 1e-9, r.site, r.application, r.entity,
                                 static_cast<int>(kind.size()), kind.data(), marking, r.north_m, r.east_m,
                                 r.depth_m, hdg, r.speed_mps, r.destroyed ? 1 : 0);
      if (n < 0) write_error_.store(true);
    }
    if (finishing && !any) break;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

bool TracksWriter::close(std::string& error) {
  if (!f_) return true;
  done_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  const bool ok = std::fclose(f_) == 0 && !write_error_.load();
  f_ = nullptr;
  if (!ok) error = "tracks CSV output: write error";
  return ok;
}

}  // namespace keel::app
