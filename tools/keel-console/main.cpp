// keel-console: a console emulator for people without console hardware. A terminal UI
// (ncurses) drawing the three panels of the thesis' Figures 8-10 (Helm, Officer of the
// Deck, Weapons Officer), driven from the keyboard, showing the master state Keel sends
// back, and sending exactly the frames a physical console sends (panels_can/
// console_emulator.hpp: authenticated with the station's key) over any Keel CAN backend.
//
//   keel-console --can cannelloni:127.0.0.1:20000:20001 --station 1 --role helm --key-file K
//   keel-console --can socketcan:vcan0 --station 2 --role all --key-file K
//   keel-console ... --joystick /dev/input/event3       (helm through JoystickAxes)
//   keel-console ... --headless < commands               (no screen: one command a line)
//
// Keys (also shown on screen): Tab next panel; c claim / r release the focused panel's
// role (F1/F2/F3 claim helm/OOD/weapons, F5/F6/F7 release); q quit. Helm: Left/Right
// rudder, Up/Down stern planes, PgUp/PgDn fairwater planes, +/- engine order telegraph,
// [ ] shaft rpm, 0 centre the planes and rudder. OOD: Left/Right ordered course, Up/Down
// ordered depth, +/- ordered speed, f/a forward/aft vents, b blow, h autohelm, p raise/
// lower the periscope, [ ] azimuth, PgUp/PgDn elevation, z zoom, m mark, t TMA tracker,
// s send the solution to fire control. Weapons: t tube,
// Left/Right torpedo course, Up/Down torpedo depth, +/- torpedo speed, a aim (gyro/TDC),
// f fire, w weapon to load, L load, o flood, d open / s shut the muzzle door, b/B n/N k/K
// v/V the TDC's bearing, range, course and speed, e enter the solution, y Tomahawk
// mission, l Tomahawk launch, [ ] Harpoon bearing, h Harpoon launch. The panel shows
// every tube, the load left, the TDC's gyro angle, lead, AOB and run time, the last refusal.
//
// Headless commands: "claim ROLE", "release ROLE", "set FIELD VALUE", "nudge FIELD DELTA",
// "press FIELD", "wait SECONDS", "status", "quit" (ROLE: helm|ood|weapons).
// The freshness counter survives restarts through --counter-file (a reservation is written
// ahead of use, so a restarted console never reuses a counter).
#include <fcntl.h>
#include <linux/input.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <ncurses.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/cli.hpp"

#include "hal/can/can_port.hpp"
#include "hal/can/candump.hpp"
#include "config/key_file.hpp"
#include "kernel/crew/auth.hpp"
#include "panels_can/console_emulator.hpp"

namespace {

using namespace keel;
using namespace keel::panels_can;
using kernel::Field;
namespace crew = keel::kernel::crew;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

const char* kRoleNames[3] = {"HELMSMAN", "OFFICER OF THE DECK", "WEAPONS OFFICER"};
const char* kRoleShort[3] = {"helm", "ood", "weapons"};

std::string holder_text(uint8_t h, uint8_t me) {
  if (h == me) return "you (station " + std::to_string(me) + ")";
  if (h == kHolderAutohelm) return "AUTOHELM";
  if (h == kHolderNone) return "free";
  if (h == 0) return "scenario";
  return "station " + std::to_string(h);
}

std::string eot_name(double v) {
  const auto i = static_cast<size_t>(std::lround(v));
  return i < kernel::kEotNames.size() ? std::string(kernel::kEotNames[i]) : "?";
}

// --- freshness counter persistence --------------------------------------------------------
class CounterFile {
 public:
  static constexpr uint64_t kBlock = 1000;
  explicit CounterFile(std::string path) : path_(std::move(path)) {}
  // The first counter value this run may use after (all earlier ones may have been used).
  uint64_t start() {
    uint64_t v = 0;
    if (!path_.empty()) {
      std::ifstream in(path_);
      in >> v;
    }
    reserved_ = v;
    return v;
  }
  // Before using counters up to `c`, make sure the file says at least that much.
  bool reserve(uint64_t c) {
    if (path_.empty() || c <= reserved_) return true;
    reserved_ = c + kBlock;
    std::ofstream out(path_ + ".tmp", std::ios::trunc);
    out << reserved_ << '\n';
    out.close();
    return out && std::rename((path_ + ".tmp").c_str(), path_.c_str()) == 0;
  }

 private:
  std::string path_;
  uint64_t reserved_ = 0;
};

// --- joystick (Linux evdev) ----------------------------------------------------------------
class Joystick {
 public:
  bool open(const std::string& path, std::string& err) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
      err = path + ": " + std::strerror(errno);
      return false;
    }
    for (size_t code : {size_t{ABS_X}, size_t{ABS_Y}, size_t{ABS_THROTTLE}, size_t{ABS_Z}}) {
      input_absinfo ai{};
      const unsigned long req = EVIOCGABS(static_cast<unsigned>(code));  // NOLINT
      if (::ioctl(fd_, req, &ai) == 0 && ai.maximum > ai.minimum) {
        range_[code] = {ai.minimum, ai.maximum};
        value_[code] = ai.value;
      }
    }
    return true;
  }
  // Reads pending events; true when an axis moved.
  bool read() {
    bool moved = false;
    input_event ev{};
    while (fd_ >= 0 && ::read(fd_, &ev, sizeof ev) == static_cast<ssize_t>(sizeof ev)) {
      if (ev.type == EV_ABS && ev.code < value_.size()) {
        value_[ev.code] = ev.value;
        moved = true;
      }
    }
    return moved;
  }
  double axis(int code) const {
    return normalise_axis(value_[static_cast<size_t>(code)], range_[static_cast<size_t>(code)].first,
                          range_[static_cast<size_t>(code)].second);
  }
  double throttle() const {
    const bool has_throttle = range_[ABS_THROTTLE].second > range_[ABS_THROTTLE].first &&
                              (range_[ABS_THROTTLE] != std::pair<int32_t, int32_t>{-32768, 32767} ||
                               value_[ABS_THROTTLE] != 0);
    return has_throttle ? axis(ABS_THROTTLE) : axis(ABS_Z);
  }
  bool active() const { return fd_ >= 0; }
  ~Joystick() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int fd_ = -1;
  std::array<std::pair<int32_t, int32_t>, ABS_CNT> range_ = [] {
    std::array<std::pair<int32_t, int32_t>, ABS_CNT> r{};
    r.fill({-32768, 32767});  // a FIFO or a device without EVIOCGABS: the usual range
    return r;
  }();
  std::array<int32_t, ABS_CNT> value_{};
};

struct App {
  std::unique_ptr<hal::CanPort> port;
  std::unique_ptr<ConsoleEmulator> emu;
  std::unique_ptr<crew::Signer> signer;
  CounterFile counters{""};
  Joystick joystick;
  std::string spec;
  int focus = 0;  // index into roles[]
  std::vector<uint8_t> roles;
  std::string message;  // last action, shown at the bottom
  uint64_t rx_frames = 0;
  uint64_t tx_frames = 0;
  uint64_t tx_full = 0;
  FILE* log = nullptr;

  void pump(int64_t t) {
    std::array<hal::RxFrame, 64> rx{};
    for (size_t n; (n = port->receive(rx)) > 0;) {
      for (size_t i = 0; i < n; ++i) {
        emu->on_frame(rx[i].frame, t);
        log_frame(rx[i].rx_time_ns, rx[i].frame);
      }
      rx_frames += n;
    }
    if (joystick.active() && joystick.read()) {
      emu->axes(joystick.axis(ABS_X), joystick.axis(ABS_Y), joystick.throttle());
    }
    std::array<hal::CanFrame, ConsoleEmulator::kMaxOut> out{};
    const size_t n = emu->poll(t, out);
    if (signer) (void)counters.reserve(signer->counter() + 1);
    size_t sent = 0;
    while (sent < n) {
      const size_t k = port->send({out.data() + sent, n - sent});
      if (k == 0) {
        ++tx_full;
        break;  // the bus is full: those frames are lost, like a console's full mailbox
      }
      for (size_t i = 0; i < k; ++i) log_frame(hal::can_wall_time_ns(), out[sent + i]);
      sent += k;
    }
    tx_frames += sent;
  }
  void log_frame(int64_t t_ns, const hal::CanFrame& f) {
    if (log == nullptr) return;
    char buf[hal::kCandumpLineMax];
    const size_t k = hal::format_candump_line(t_ns, port->name(), f, buf);
    std::fwrite(buf, 1, k, log);
  }
};

// --- drawing ---------------------------------------------------------------------------------
void bar(int y, int x, int width, double v, double lo, double hi) {
  // A centre-zero indicator: '|' at zero, '#' from zero to the value.
  const int mid = x + width / 2;
  const double frac = (v - lo) / (hi - lo);
  const int pos = x + static_cast<int>(std::lround(frac * (width - 1)));
  mvaddch(y, x - 1, '[');
  for (int i = 0; i < width; ++i) {
    const int c = x + i;
    char ch = '-';
    if ((c >= mid && c <= pos) || (c <= mid && c >= pos)) ch = '#';
    if (c == mid) ch = '|';
    mvaddch(y, c, static_cast<chtype>(ch));
  }
  mvaddch(y, x + width, ']');
}

void box_title(int y, int x, int h, int w, const std::string& title, bool focused, bool held) {
  if (focused) attron(A_BOLD);
  // Plain ASCII frames: readable in any terminal, in logs and in tmux capture-pane.
  mvhline(y, x, '-', w);
  mvhline(y + h - 1, x, '-', w);
  mvvline(y, x, '|', h);
  mvvline(y, x + w - 1, '|', h);
  mvaddch(y, x, '+');
  mvaddch(y, x + w - 1, '+');
  mvaddch(y + h - 1, x, '+');
  mvaddch(y + h - 1, x + w - 1, '+');
  mvprintw(y, x + 2, " %s%s ", title.c_str(), held ? " [HELD]" : "");
  if (focused) attroff(A_BOLD);
}

void draw_helm(App& a, int y, int x, int w, bool focus) {
  const MasterView& m = a.emu->master();
  ConsoleEmulator& e = *a.emu;
  const bool held = e.holds(kRoleHelm);
  box_title(y, x, 20, w, kRoleNames[0], focus, held);
  mvprintw(y + 1, x + 2, "Helm: %s", holder_text(m.holder[kRoleHelm], e.station()).c_str());
  mvprintw(y + 2, x + 2, "            ORDERED      ACTUAL");
  mvprintw(y + 3, x + 2, "Depth   %9.1f m  %9.1f m", m.controls[static_cast<size_t>(Field::kOrderedDepthM)], m.depth_m);
  mvprintw(y + 4, x + 2, "Course  %9.1f deg%9.1f deg", m.controls[static_cast<size_t>(Field::kOrderedCourseDeg)], m.course_deg);
  mvprintw(y + 5, x + 2, "Speed   %9.1f kn %9.1f kn", m.controls[static_cast<size_t>(Field::kOrderedSpeedKn)], m.speed_kn);
  mvprintw(y + 7, x + 2, "Rudder       %+6.1f deg (actual %+6.1f)", e.value(Field::kRudderDeg), m.actual_rudder_deg);
  bar(y + 8, x + 4, w - 10, m.actual_rudder_deg, -30, 30);
  mvprintw(y + 9, x + 2, "Stern planes %+6.1f deg (actual %+6.1f)", e.value(Field::kSternPlanesDeg), m.actual_stern_planes_deg);
  bar(y + 10, x + 4, w - 10, m.actual_stern_planes_deg, -25, 25);
  mvprintw(y + 11, x + 2, "Fairwater    %+6.1f deg (actual %+6.1f)", e.value(Field::kFairwaterPlanesDeg), m.actual_fairwater_planes_deg);
  bar(y + 12, x + 4, w - 10, m.actual_fairwater_planes_deg, -25, 25);
  mvprintw(y + 14, x + 2, "EOT [%s]  rpm %+4.0f (act %+4.0f)", eot_name(e.value(Field::kEot)).c_str(),
           e.value(Field::kRpm), m.actual_rpm);
  mvprintw(y + 15, x + 2, "Pitch %+5.1f deg   autohelm %s", m.pitch_deg, m.alarm_autohelm ? "ENGAGED" : "off");
  mvprintw(y + 17, x + 2, "<-/-> rudder  Up/Dn planes  PgUp/Dn fairwater");
  mvprintw(y + 18, x + 2, "+/- EOT  [ ] rpm  0 centre  c claim  r release");
}

void draw_ood(App& a, int y, int x, int w, bool focus) {
  const MasterView& m = a.emu->master();
  ConsoleEmulator& e = *a.emu;
  const bool held = e.holds(kRoleOod);
  box_title(y, x, 20, w, kRoleNames[1], focus, held);
  mvprintw(y + 1, x + 2, "OOD: %s", holder_text(m.holder[kRoleOod], e.station()).c_str());
  mvprintw(y + 2, x + 2, "ORDERS        SET      ACTUAL");
  mvprintw(y + 3, x + 2, "Course   %8.1f deg %8.1f deg", e.value(Field::kOrderedCourseDeg), m.course_deg);
  mvprintw(y + 4, x + 2, "Depth    %8.1f m   %8.1f m", e.value(Field::kOrderedDepthM), m.depth_m);
  mvprintw(y + 5, x + 2, "Speed    %8.1f kn  %8.1f kn", e.value(Field::kOrderedSpeedKn), m.speed_kn);
  mvprintw(y + 7, x + 2, "Vent fwd [%s]  Vent aft [%s]  Blow [%s]", e.value(Field::kMbtVentFwd) != 0 ? "OPEN" : "shut",
           e.value(Field::kMbtVentAft) != 0 ? "OPEN" : "shut", e.value(Field::kBlow) != 0 ? "BLOW" : " -- ");
  mvprintw(y + 8, x + 2, "Autohelm [%s]", e.value(Field::kAutohelm) != 0 ? "ENGAGED" : "off");
  static constexpr const char* kMast[] = {"lowered", "RAISING", "RAISED", "LOWERING"};
  static constexpr const char* kRefusal[] = {"", "mast not raised", "head under", "outside the field",
                                             "hidden by the sea", "beyond the horizon", "beyond visibility"};
  mvprintw(y + 9, x + 2, "SCOPE %-8s %s  az %5.1f R %5.1f T  el %+5.1f", kMast[m.mast & 3u],
           e.value(Field::kPeriscopeZoom) != 0 ? "6x " : "1.5x", e.value(Field::kPeriscopeAzimuthDeg),
           m.true_bearing_deg, e.value(Field::kPeriscopeElevationDeg));
  const double hm = e.value(Field::kStadimeterHeightM);
  if (m.marks > 0) {
    mvprintw(y + 10, x + 2, "MARK %s T%-2u B %5.1f+-%.2f  R %s", e.value(Field::kPeriscopeMark) != 0 ? "*" : " ",
             m.mark_tracker, m.mark_bearing_deg, m.mark_bearing_sigma_deg,
             m.mark_range_valid ? (std::to_string(static_cast<int>(m.mark_range_m)) + "+-" +
                                   std::to_string(static_cast<int>(m.mark_range_sigma_m)) + " m").c_str()
                                : "----");
  } else {
    mvprintw(y + 10, x + 2, "MARK %s (none)", e.value(Field::kPeriscopeMark) != 0 ? "*" : " ");
  }
  mvprintw(y + 11, x + 2, "%s%s%s%s  H %s  %u in view", m.alarm_mast_too_fast ? "MAST TOO FAST " : "",
           m.alarm_head_under ? "HEAD UNDER " : "", m.last_refusal != 0 ? "refused: " : "",
           m.last_refusal < 7 ? kRefusal[m.last_refusal] : "?",
           hm > 0 ? (std::to_string(static_cast<int>(hm)) + " m").c_str() : "table", m.in_view);
  int row = 0;
  for (size_t i = 0; i < m.trackers.size() && row < 4; ++i) {
    const auto& tr = m.trackers[i];
    if (!tr.seen || tr.age_s > 60) continue;
    mvprintw(y + 12 + row / 2, x + 2 + (row % 2) * 24, "T%-2zu %5.1f %+5.1fdB %s%s", i + 1, tr.bearing_deg,
             tr.signal_excess_db, tr.from_sonar ? "S" : "-", tr.from_periscope ? "P" : "-");
    ++row;
  }
  if (row == 0) mvprintw(y + 12, x + 2, "TRACKERS (none)");
  if (m.solution_valid) {
    mvprintw(y + 14, x + 2, "TMA T%-2u R %5.2f+-%.2f km C %05.1f+-%.0f S %4.1f kn %s", m.solution_tracker,
             m.solution_range_m / 1000, m.solution_range_sigma_m / 1000, m.solution_course_deg,
             m.solution_course_sigma_deg, m.solution_speed_kn, m.solution_converged ? "OK" : "--");
  } else {
    mvprintw(y + 14, x + 2, "TMA T%-2u (no solution yet)", m.solution_tracker);
  }
  mvprintw(y + 16, x + 2, "<-/-> course Up/Dn depth +/- speed f/a vents");
  mvprintw(y + 17, x + 2, "b blow h autohelm p scope [ ] az PgUp/Dn el z zoom");
  mvprintw(y + 18, x + 2, "m mark t tracker s send c claim r release");
}

void draw_weapons(App& a, int y, int x, int w, bool focus) {
  const MasterView& m = a.emu->master();
  ConsoleEmulator& e = *a.emu;
  const bool held = e.holds(kRoleWeapons);
  static const char* kTube[] = {"empty", "reload", "loaded", "flood", "flooded", "opening", "OPEN", "fired", "shutting"};
  static const char* kWeapon[] = {"-", "TORP", "HARP", "TLAM"};
  static const char* kLoad[] = {"torpedo", "harpoon", "tomahawk"};
  static const char* kRefusal[] = {"",         "tube empty",  "not flooded", "door shut",  "too deep",
                                   "too fast", "no solution", "role not held", "load exhausted", "out of range",
                                   "wrong weapon", "tube busy", "no mission", "pool full"};
  box_title(y, x, 20, w, kRoleNames[2], focus, held);
  mvprintw(y + 1, x + 2, "Weapons: %s   in flight %u%s%s", holder_text(m.holder[kRoleWeapons], e.station()).c_str(),
           m.in_flight, m.alarm_own_ship_hit ? "  ** OWN SHIP HIT **" : "", m.alarm_wire_cut ? "  wire cut" : "");
  const int tube = static_cast<int>(std::lround(e.value(Field::kTube)));
  mvprintw(y + 2, x + 2, "TUBES ");
  for (int t = 1; t <= 4; ++t) {
    const auto i = static_cast<size_t>(t - 1);
    printw(t == tube ? "[%d %s %s] " : " %d %s %s  ", t, kWeapon[std::min<uint8_t>(m.tube_weapon[i], 3)],
           kTube[std::min<uint8_t>(m.tube_state[i], 8)]);
  }
  mvprintw(y + 3, x + 2, "LOAD torp %u harp %u tlam %u   next: %s", m.stowed_torpedo, m.stowed_harpoon,
           m.stowed_tomahawk, kLoad[std::min<long>(std::lround(e.value(Field::kLoadWeapon)), 2)]);
  mvprintw(y + 5, x + 2, "TORPEDO  gyro %5.1f deg  depth %3.0f m  speed %2.0f kn  aim %s  %s",
           e.value(Field::kTorpedoCourseDeg), e.value(Field::kTorpedoDepthM), e.value(Field::kTorpedoSpeedKn),
           e.value(Field::kTorpedoAim) != 0 ? "TDC" : "gyro", e.value(Field::kTorpedoFire) != 0 ? "** FIRE **" : "");
  mvprintw(y + 6, x + 2, "TDC in  B %05.1f R %5.0f m C %05.1f S %4.1f kn %s", e.value(Field::kTdcBearingDeg),
           e.value(Field::kTdcRangeM), e.value(Field::kTdcCourseDeg), e.value(Field::kTdcSpeedKn),
           m.solution_entered ? (m.solution_source == 2 ? "(sensors)" : "(order)") : "(none)");
  if (m.fc_valid) {
    mvprintw(y + 7, x + 2, "TDC out gyro %+6.1f lead %+5.1f AOB %+6.1f run %4.0f s R %5.0f m %s", m.gyro_deg,
             m.lead_deg, m.aob_deg, m.run_time_s, m.fc_range_m, m.fc_in_range ? "IN RANGE" : "OUT OF RANGE");
  } else {
    mvprintw(y + 7, x + 2, "TDC out (no intercept)");
  }
  mvprintw(y + 9, x + 2, "TOMAHAWK mission %d  %s", static_cast<int>(std::lround(e.value(Field::kTomahawkMission))),
           e.value(Field::kTomahawkLaunch) != 0 ? "** LAUNCH **" : "[ launch ]");
  mvprintw(y + 10, x + 2, "HARPOON  bearing %6.1f deg  %s", e.value(Field::kHarpoonBearingDeg),
           e.value(Field::kHarpoonLaunch) != 0 ? "** LAUNCH **" : "[ launch ]");
  mvprintw(y + 11, x + 2, "Own ship course %6.1f deg depth %6.1f m%s  last refusal: %s", m.course_deg, m.depth_m,
           m.own_damage ? "  DAMAGED" : "", kRefusal[std::min<uint8_t>(m.weapons_refusal, 13)]);
  mvprintw(y + 13, x + 2, "t tube <-/-> gyro Up/Dn depth +/- speed a aim f fire");
  mvprintw(y + 14, x + 2, "w weapon L load o flood d door open s door shut");
  mvprintw(y + 15, x + 2, "b/B tdc brg n/N range k/K course v/V speed e enter");
  mvprintw(y + 16, x + 2, "y mission l launch [ ] harpoon brg h harpoon launch");
  mvprintw(y + 17, x + 2, "c claim  r release");
}

void draw(App& a, int64_t t) {
  erase();
  const MasterView& m = a.emu->master();
  const double age = m.last_rx_ms < 0 ? -1 : static_cast<double>(t - m.last_rx_ms) / 1000.0;
  mvprintw(0, 0, "keel-console  station %u  on %s  |  master state: %llu frames, %s", a.emu->station(),
           a.spec.c_str(), static_cast<unsigned long long>(m.frames),
           age < 0 ? "none yet" : (age < 1.0 ? "live" : "STALE"));
  std::string alarms;
  if (m.alarm_console_lost) alarms += " CONSOLE_LOST(station " + std::to_string(m.lost_station) + ")";
  if (m.alarm_inputs_refused) alarms += " INPUTS_REFUSED";
  if (m.alarm_autohelm) alarms += " AUTOHELM";
  if (m.alarm_bench_mode) alarms += " BENCH_MODE(unauthenticated)";
  if (m.alarm_no_keys) alarms += " NO_KEYS";
  if (m.alarm_log_write_failed) alarms += " LOG_WRITE_FAILED";
  if (m.alarm_dis_send_failed) alarms += " DIS_SEND_FAILED";
  if (m.alarm_deadline_missed) alarms += " DEADLINE_MISSED";
  const char* bus[] = {"active", "warning", "passive", "BUS-OFF"};
  mvprintw(1, 0, "HELM: %s | OOD: %s | WEAPONS: %s | bus %s | refused %u | alarms:%s",
           holder_text(m.holder[0], a.emu->station()).c_str(), holder_text(m.holder[1], a.emu->station()).c_str(),
           holder_text(m.holder[2], a.emu->station()).c_str(), bus[m.bus_state & 3], m.refused_total,
           alarms.empty() ? " none" : alarms.c_str());
  // A remote bridge's report of its bus (cannelloni error frames) is unauthenticated: shown,
  // as advisory, beside Keel's own bus state, never as an alarm.
  if (m.remote_bus_state != 0 || m.remote_bus_reason != 0) {
    const char* reason[] = {"none", "bus-off", "controller", "restarted", "no ack", "bus error", "other", "?"};
    mvprintw(2, 0, "remote bus state (advisory, reported by the CAN bridge, unverified): %s, last error: %s",
             bus[m.remote_bus_state & 3], reason[m.remote_bus_reason & 7]);
  }
  const int cols = COLS;
  const int n = static_cast<int>(a.roles.size());
  const int w = n > 0 ? std::max(50, std::min(60, cols / n)) : 50;
  for (int i = 0; i < n; ++i) {
    const int x = i * w;
    const bool focus = i == a.focus;
    switch (a.roles[static_cast<size_t>(i)]) {
      case kRoleHelm: draw_helm(a, 3, x, w, focus); break;
      case kRoleOod: draw_ood(a, 3, x, w, focus); break;
      default: draw_weapons(a, 3, x, w, focus); break;
    }
  }
  mvprintw(24, 0, "Tab next panel  F1/F2/F3 claim helm/ood/weapons  F5/F6/F7 release  q quit   "
                  "frames out %llu in %llu%s",
           static_cast<unsigned long long>(a.tx_frames), static_cast<unsigned long long>(a.rx_frames),
           a.tx_full ? "  (bus full: frames lost)" : "");
  mvprintw(25, 0, "%s", a.message.c_str());
  refresh();
}

bool handle_key(App& a, int ch, int64_t t) {
  ConsoleEmulator& e = *a.emu;
  const uint8_t role = a.roles.empty() ? kRoleHelm : a.roles[static_cast<size_t>(a.focus)];
  auto claim = [&](uint8_t r) {
    e.claim(r);
    a.message = std::string("claim ") + kRoleShort[r] + " sent";
  };
  auto release = [&](uint8_t r) {
    e.release(r);
    a.message = std::string("release ") + kRoleShort[r] + " sent";
  };
  switch (ch) {
    case 'q': return false;
    case '\t': a.focus = a.roles.empty() ? 0 : (a.focus + 1) % static_cast<int>(a.roles.size()); return true;
    case KEY_F(1): claim(kRoleHelm); return true;
    case KEY_F(2): claim(kRoleOod); return true;
    case KEY_F(3): claim(kRoleWeapons); return true;
    case KEY_F(5): release(kRoleHelm); return true;
    case KEY_F(6): release(kRoleOod); return true;
    case KEY_F(7): release(kRoleWeapons); return true;
    case 'c': claim(role); return true;
    case 'r': release(role); return true;
    default: break;
  }
  if (role == kRoleHelm) {
    switch (ch) {
      case KEY_LEFT: e.nudge(Field::kRudderDeg, -1); break;
      case KEY_RIGHT: e.nudge(Field::kRudderDeg, 1); break;
      case KEY_UP: e.nudge(Field::kSternPlanesDeg, 1); break;
      case KEY_DOWN: e.nudge(Field::kSternPlanesDeg, -1); break;
      case KEY_PPAGE: e.nudge(Field::kFairwaterPlanesDeg, 1); break;
      case KEY_NPAGE: e.nudge(Field::kFairwaterPlanesDeg, -1); break;
      case '+': case '=': e.nudge(Field::kEot, 1); break;
      case '-': e.nudge(Field::kEot, -1); break;
      case ']': e.nudge(Field::kRpm, 10); break;
      case '[': e.nudge(Field::kRpm, -10); break;
      case '0':
        e.set(Field::kRudderDeg, 0);
        e.set(Field::kSternPlanesDeg, 0);
        e.set(Field::kFairwaterPlanesDeg, 0);
        break;
      default: break;
    }
  } else if (role == kRoleOod) {
    switch (ch) {
      case KEY_LEFT: e.nudge(Field::kOrderedCourseDeg, -5); break;
      case KEY_RIGHT: e.nudge(Field::kOrderedCourseDeg, 5); break;
      case KEY_UP: e.nudge(Field::kOrderedDepthM, -5); break;
      case KEY_DOWN: e.nudge(Field::kOrderedDepthM, 5); break;
      case '+': case '=': e.nudge(Field::kOrderedSpeedKn, 1); break;
      case '-': e.nudge(Field::kOrderedSpeedKn, -1); break;
      case 'f': e.toggle(Field::kMbtVentFwd); break;
      case 'a': e.toggle(Field::kMbtVentAft); break;
      case 'b': e.toggle(Field::kBlow); break;
      case 'h': e.toggle(Field::kAutohelm); break;
      case 'p': e.toggle(Field::kPeriscope); break;
      case ']': e.nudge(Field::kPeriscopeAzimuthDeg, 5); break;
      case '[': e.nudge(Field::kPeriscopeAzimuthDeg, -5); break;
      case KEY_PPAGE: e.nudge(Field::kPeriscopeElevationDeg, 1); break;
      case KEY_NPAGE: e.nudge(Field::kPeriscopeElevationDeg, -1); break;
      case 'm': e.press(Field::kPeriscopeMark, t); break;
      case 'z': e.toggle(Field::kPeriscopeZoom); break;
      case 't': e.set(Field::kTmaTracker, std::fmod(e.value(Field::kTmaTracker) + 1, 17.0)); break;
      case 's': e.press(Field::kSolutionSend, t); break;
      default: break;
    }
  } else {
    switch (ch) {
      case 't': e.set(Field::kTube, std::fmod(e.value(Field::kTube), 4.0) + 1); break;
      case KEY_LEFT: e.nudge(Field::kTorpedoCourseDeg, -5); break;
      case KEY_RIGHT: e.nudge(Field::kTorpedoCourseDeg, 5); break;
      case KEY_UP: e.nudge(Field::kTorpedoDepthM, -10); break;
      case KEY_DOWN: e.nudge(Field::kTorpedoDepthM, 10); break;
      case '+': case '=': e.nudge(Field::kTorpedoSpeedKn, 1); break;
      case '-': e.nudge(Field::kTorpedoSpeedKn, -1); break;
      case 'f': e.press(Field::kTorpedoFire, t); break;
      case 'y': e.set(Field::kTomahawkMission, std::fmod(e.value(Field::kTomahawkMission) + 1, 9.0)); break;
      case 'l': e.press(Field::kTomahawkLaunch, t); break;
      case 'a': e.toggle(Field::kTorpedoAim); break;
      case 'w': e.set(Field::kLoadWeapon, std::fmod(e.value(Field::kLoadWeapon) + 1, 3.0)); break;
      case 'L': e.press(Field::kTubeLoad, t); break;
      case 'o': e.press(Field::kTubeFlood, t); break;
      case 'd': e.press(Field::kTubeDoorOpen, t); break;
      case 's': e.press(Field::kTubeDoorShut, t); break;
      case 'b': e.nudge(Field::kTdcBearingDeg, 1); break;
      case 'B': e.nudge(Field::kTdcBearingDeg, -1); break;
      case 'n': e.nudge(Field::kTdcRangeM, 100); break;
      case 'N': e.nudge(Field::kTdcRangeM, -100); break;
      case 'k': e.nudge(Field::kTdcCourseDeg, 5); break;
      case 'K': e.nudge(Field::kTdcCourseDeg, -5); break;
      case 'v': e.nudge(Field::kTdcSpeedKn, 1); break;
      case 'V': e.nudge(Field::kTdcSpeedKn, -1); break;
      case 'e': e.press(Field::kTdcEnter, t); break;
      case ']': e.nudge(Field::kHarpoonBearingDeg, 5); break;
      case '[': e.nudge(Field::kHarpoonBearingDeg, -5); break;
      case 'h': e.press(Field::kHarpoonLaunch, t); break;
      default: break;
    }
  }
  return true;
}

int role_arg(const std::string& s) {
  if (s == "helm" || s == "helmsman") return kRoleHelm;
  if (s == "ood") return kRoleOod;
  if (s == "weapons") return kRoleWeapons;
  return -1;
}

int run_ui(App& a) {
  initscr();
  cbreak();
  noecho();
  keypad(stdscr, TRUE);
  curs_set(0);
  timeout(20);
  int64_t last_draw = 0;
  bool go = true;
  while (go && !g_stop) {
    const int64_t t = now_ms();
    for (int ch; (ch = getch()) != ERR;) {
      if (!handle_key(a, ch, t)) go = false;
    }
    a.pump(t);
    if (t - last_draw >= 100) {
      draw(a, t);
      last_draw = t;
    }
  }
  endwin();
  return 0;
}

void print_status(App& a) {
  const MasterView& m = a.emu->master();
  std::printf("status station=%u frames=%llu helm=%u ood=%u weapons=%u course_deg=%.2f depth_m=%.2f speed_kn=%.2f "
              "rudder_deg=%.2f actual_rudder_deg=%.2f autohelm=%d console_lost=%d refused=%u sent=%llu\n",
              a.emu->station(), static_cast<unsigned long long>(m.frames), m.holder[0], m.holder[1], m.holder[2],
              m.course_deg, m.depth_m, m.speed_kn, m.controls[0], m.actual_rudder_deg, m.alarm_autohelm ? 1 : 0,
              m.alarm_console_lost ? 1 : 0, m.refused_total, static_cast<unsigned long long>(a.tx_frames));
  std::fflush(stdout);
}

// Headless: commands from stdin, the bus pumped every 10 ms meanwhile.
int run_headless(App& a) {
  std::string line;
  auto pump_for = [&](double seconds) {
    const int64_t end = now_ms() + static_cast<int64_t>(seconds * 1000);
    do {
      a.pump(now_ms());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } while (now_ms() < end && !g_stop);
  };
  while (!g_stop && std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::string cmd, arg;
    double v = 0;
    in >> cmd;
    if (cmd.empty() || cmd[0] == '#') continue;
    if (cmd == "quit") break;
    if (cmd == "status") {
      pump_for(0);
      print_status(a);
      continue;
    }
    if (cmd == "wait") {
      in >> v;
      pump_for(v);
      continue;
    }
    in >> arg;
    if (cmd == "claim" || cmd == "release") {
      const int r = role_arg(arg);
      if (r < 0) {
        std::cerr << "keel-console: '" << line << "': role must be helm, ood or weapons\n";
        return 3;
      }
      cmd == "claim" ? a.emu->claim(static_cast<uint8_t>(r)) : a.emu->release(static_cast<uint8_t>(r));
      pump_for(0);
      continue;
    }
    const auto f = kernel::field_by_name(arg);
    if (!f) {
      std::cerr << "keel-console: '" << line << "': unknown field '" << arg << "'\n";
      return 3;
    }
    if (cmd == "press") {
      a.emu->press(*f, now_ms());
    } else if (cmd == "set" && (in >> v)) {
      a.emu->set(*f, v);
    } else if (cmd == "nudge" && (in >> v)) {
      a.emu->nudge(*f, v);
    } else {
      std::cerr << "keel-console: '" << line << "': expected set|nudge FIELD VALUE, press FIELD\n";
      return 3;
    }
    pump_for(0);
  }
  pump_for(0.05);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"keel-console: helm / OOD / weapons console emulator for Keel's CAN bus"};
  std::string spec, key_file, role_s = "all", counter_path, joystick_path, log_path;
  int station = 1;
  bool headless = false;
  cli.add_option("--can", spec, "socketcan:IFACE | cannelloni:HOST:PORT[:LOCALPORT] | inproc")->required();
  cli.add_option("--station", station, "This console's station id, 1..15")->check(CLI::Range(1, 15));
  cli.add_option("--role", role_s, "helm | ood | weapons | all (the panels this console has)")
      ->check(CLI::IsMember({"helm", "ood", "weapons", "all"}));
  cli.add_option("--key-file", key_file, "Crew key file with this station's key (frames unsigned without it)");
  cli.add_option("--counter-file", counter_path, "Where the freshness counter survives restarts");
  cli.add_option("--joystick", joystick_path, "Linux joystick (evdev /dev/input/eventN): helm via JoystickAxes");
  cli.add_option("--can-log", log_path, "Write every frame in and out to this candump log");
  cli.add_flag("--headless", headless, "No screen: read commands from stdin (see the source header)");
  keel::app::cli_conventions(cli, "keel-console");
  if (const int rc = keel::app::parse_cli(cli, argc, argv, "keel-console"); rc >= 0) return rc;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  App a;
  a.spec = spec;
  std::string err;
  hal::CanSpec cs;
  if (!hal::parse_can_spec(spec, cs, err)) {
    std::cerr << "keel-console: " << err << '\n';
    return 2;
  }
  a.port = hal::make_can_port(cs);
  hal::CanPortConfig pc;
  pc.filters = {{0x500, 0x700, false}};  // the master-state frames only
  if (!a.port->open(pc, err)) {
    std::cerr << "keel-console: " << err << '\n';
    return 4;
  }
  ConsoleOptions opt;
  opt.station = static_cast<uint8_t>(station);
  opt.roles = role_s == "all" ? uint8_t{0x07} : static_cast<uint8_t>(1u << role_arg(role_s));
  for (uint8_t r = 0; r < 3; ++r) {
    if ((unsigned{opt.roles} >> r) & 1u) a.roles.push_back(r);
  }
  opt.console_kind = role_s == "helm" ? (joystick_path.empty() ? 1 : 3) : role_s == "ood" ? 4 : role_s == "weapons" ? 5 : 6;
  opt.joystick = !joystick_path.empty();
  if (!key_file.empty()) {
    std::vector<crew::StationKey> keys;
    if (!keel::config::read_key_file(key_file, keys, err)) {
      std::cerr << "keel-console: " << err << '\n';
      return 3;
    }
    for (const auto& k : keys) {
      if (k.id != station) continue;
      a.signer = std::make_unique<crew::Signer>();
      if (!a.signer->configure(k.id, k.key, err)) {
        std::cerr << "keel-console: " << err << '\n';
        return 3;
      }
    }
    if (!a.signer) {
      std::cerr << "keel-console: " << key_file << ": no key for station " << station << '\n';
      return 3;
    }
    a.counters = CounterFile(counter_path);
    a.signer->set_counter(a.counters.start());
  } else {
    std::cerr << "keel-console: no --key-file: frames go out unsigned (Keel refuses them unless in bench mode)\n";
  }
  if (opt.joystick && !a.joystick.open(joystick_path, err)) {
    std::cerr << "keel-console: joystick " << err << '\n';
    return 4;
  }
  if (!log_path.empty() && (a.log = std::fopen(log_path.c_str(), "w")) == nullptr) {
    std::cerr << "keel-console: cannot write " << log_path << '\n';
    return 4;
  }
  a.emu = std::make_unique<ConsoleEmulator>(opt, a.signer.get());
  const int rc = headless ? run_headless(a) : run_ui(a);
  if (a.log != nullptr) std::fclose(a.log);
  return rc;
}
