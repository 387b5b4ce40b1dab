// When a batch output writer (CsvWriter, TracksWriter) takes its next row: every
// `interval_ns` of simulated time from a start time, or every tick when the interval is 0.
// A tick within 1 ns of the due time counts (rounding of dt); a tick past several due
// times takes one row and the schedule resumes from it. Kernel thread only (emit phase).
#pragma once

#include <cstdint>

namespace keel::app {

class OutputSchedule {
 public:
  explicit OutputSchedule(int64_t interval_ns) noexcept : interval_ns_(interval_ns) {}
  // The first row after the one taken at `t_ns` (freeze).
  void start(int64_t t_ns) noexcept { next_ns_ = t_ns + interval_ns_; }
  // True when a row is due at `t_ns`; advances the schedule.
  [[nodiscard]] bool due(int64_t t_ns) noexcept {
    if (t_ns + 1 < next_ns_) return false;
    const int64_t step = interval_ns_ > 0 ? interval_ns_ : 1;
    next_ns_ += step;
    if (next_ns_ <= t_ns) next_ns_ = t_ns + step;
    return true;
  }

 private:
  int64_t interval_ns_;
  int64_t next_ns_ = 0;
};

}  // namespace keel::app
