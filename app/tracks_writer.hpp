// The batch tracks CSV (keel batch --tracks tracks.csv): where every weapon in flight and
// every contact was, one row per entity per output interval, beside the own-ship CSV.
//
// Long format, one entity per row, so a run with any number of weapons and contacts keeps
// one fixed header: t_s, id, kind, marking, north_m, east_m, depth_m, heading_deg,
// speed_mps, destroyed. `id` is the DIS entity id "site:application:entity"; `kind` is
// torpedo, harpoon, tomahawk (own weapons, from the weapons pool) or contact (the DIS
// contact list: scenario contacts and remote simulators' entities, dead-reckoned to the
// tick); depth is negative above the surface (a missile's altitude). tools/plot draws these
// tracks in its plan view (--tracks); keel-render's plan view reads the same file.
//
// Like CsvWriter: a kernel component sampling in the emit phase into a fixed ring of binary
// rows; a writer thread formats them. Batch only: a full ring makes the kernel thread yield
// until the writer has made room (simulated time, results unchanged); no row is dropped.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "app/output_schedule.hpp"
#include "kernel/component.hpp"
#include "kernel/contacts.hpp"
#include "kernel/ownship.hpp"
#include "kernel/spsc_ring.hpp"

namespace keel::kernel::weapons {
class WeaponsComponent;
}

namespace keel::app {

class TracksWriter final : public kernel::Component {
 public:
  static constexpr const char* kHeader =
      "t_s,id,kind,marking,north_m,east_m,depth_m,heading_deg,speed_mps,destroyed";
  // Opens `path` (configure phase); nullptr and `error` when it cannot. `weapons` and
  // `contacts` may be null (no weapons fitted, no DIS table): their rows are then absent.
  static std::unique_ptr<TracksWriter> open(const std::string& path, const kernel::OwnShip& own,
                                            const kernel::weapons::WeaponsComponent* weapons,
                                            const kernel::ContactList* contacts, int64_t interval_ns,
                                            std::string& error);
  ~TracksWriter() override;

  [[nodiscard]] std::string_view name() const noexcept override { return "tracks"; }
  void freeze() override;
  void emit(const kernel::TickContext& ctx) noexcept override;
  // Drains the ring, joins the writer, closes the file. False and `error` on a write error.
  bool close(std::string& error);
  [[nodiscard]] uint64_t rows() const noexcept { return rows_; }
  [[nodiscard]] uint64_t waits() const noexcept { return waits_; }

  struct Row {
    int64_t t_ns = 0;
    uint16_t site = 0, application = 0, entity = 0;
    uint8_t kind = 0;  // 0 contact, else kernel::weapons::WeaponKind
    bool destroyed = false;
    std::array<char, 12> marking{};
    double north_m = 0, east_m = 0, depth_m = 0, heading_rad = 0, speed_mps = 0;
  };

 private:
  TracksWriter(std::FILE* f, const kernel::OwnShip& own, const kernel::weapons::WeaponsComponent* weapons,
               const kernel::ContactList* contacts, int64_t interval_ns)
      : f_(f), own_(own), weapons_(weapons), contacts_(contacts), schedule_(interval_ns) {}
  void sample(int64_t t_ns) noexcept;
  void push(const Row& r) noexcept;
  void run();
  std::FILE* f_;
  const kernel::OwnShip& own_;
  const kernel::weapons::WeaponsComponent* weapons_;
  const kernel::ContactList* contacts_;
  OutputSchedule schedule_;
  kernel::SpscRing<Row, 8192> ring_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<bool> write_error_{false};
  uint64_t rows_ = 0;
  uint64_t waits_ = 0;
};

}  // namespace keel::app
