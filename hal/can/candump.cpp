#include "hal/can/candump.hpp"

#include <fstream>
#include <sstream>

#include "io/regular_file.hpp"

namespace keel::hal {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr uint32_t kRtr = 0x40000000U;
constexpr uint32_t kErr = 0x20000000U;

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

struct Out {
  std::span<char> buf;
  size_t n = 0;
  bool ok = true;
  void put(char c) noexcept {
    if (n < buf.size()) {
      buf[n++] = c;
    } else {
      ok = false;
    }
  }
  void hex(uint32_t v, int digits) noexcept {
    for (int i = digits - 1; i >= 0; --i) put(kHex[(v >> (4 * i)) & 0xF]);
  }
  void dec(uint64_t v, int min_digits) noexcept {
    char tmp[24];
    int k = 0;
    do {
      tmp[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 || k < min_digits);
    while (k > 0) put(tmp[--k]);
  }
  void str(std::string_view s) noexcept {
    for (char c : s) put(c);
  }
};

void put_frame(Out& o, const CanFrame& f) noexcept {
  if (f.error()) {
    o.hex((f.id & kCanEffMask) | kErr, 8);
  } else if (f.extended()) {
    o.hex(f.id & kCanEffMask, 8);
  } else {
    o.hex(f.id & kCanSffMask, 3);
  }
  o.put('#');
  if (f.fd()) {
    o.put('#');
    o.hex(static_cast<uint32_t>(((f.flags & kCanBrs) ? 1 : 0) | ((f.flags & kCanEsi) ? 2 : 0)), 1);
  } else if (f.remote()) {
    o.put('R');
    if (f.len > 0) o.hex(f.len, 1);
    return;
  }
  for (size_t i = 0; i < f.len; ++i) o.hex(f.data[i], 2);
}

}  // namespace

size_t format_cansend(const CanFrame& f, std::span<char> out) noexcept {
  Out o{out};
  put_frame(o, f);
  return o.ok ? o.n : 0;
}

size_t format_candump_line(int64_t t_ns, std::string_view iface, const CanFrame& f,
                           std::span<char> out) noexcept {
  Out o{out};
  const uint64_t t = t_ns < 0 ? 0 : static_cast<uint64_t>(t_ns);
  o.put('(');
  o.dec(t / 1'000'000'000, 1);
  o.put('.');
  o.dec((t % 1'000'000'000) / 1000, 6);
  o.str(") ");
  o.str(iface);
  o.put(' ');
  put_frame(o, f);
  if (f.error() && f.bridged()) o.str(" bridged");  // from a remote bridge: advisory
  o.put('\n');
  return o.ok ? o.n : 0;
}

bool parse_cansend(std::string_view s, CanFrame& f, std::string& error) {
  f = CanFrame{};
  const size_t hash = s.find('#');
  if (hash == std::string_view::npos) {
    error = "'" + std::string(s) + "': no '#' between identifier and data";
    return false;
  }
  const std::string_view id = s.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) {
    error = "'" + std::string(s) + "': identifier must be 3 (11-bit) or 8 (29-bit) hex digits";
    return false;
  }
  uint32_t v = 0;
  for (char c : id) {
    const int h = hex_value(c);
    if (h < 0) {
      error = "'" + std::string(s) + "': identifier is not hex";
      return false;
    }
    v = v << 4 | static_cast<uint32_t>(h);
  }
  if (id.size() == 3) {
    if (v > kCanSffMask) {
      error = "'" + std::string(s) + "': 11-bit identifier above 7FF";
      return false;
    }
    f.id = v;
  } else if ((v & kErr) != 0) {
    f.flags = kCanError;
    f.id = v & kCanEffMask;
  } else {
    f.flags = kCanExtended;
    f.id = v & kCanEffMask;
    if ((v & kRtr) != 0) f.flags |= kCanRemote;
  }
  std::string_view data = s.substr(hash + 1);
  if (f.remote() && !data.empty() && data[0] != 'R' && data[0] != 'r') {
    // "40000080#0004": a remote request carries no data and is never CAN FD; accepted
    // before with its data bytes, so it did not write back as it was read (tools/fuzz/candump).
    error = "'" + std::string(s) + "': the remote-request flag (40000000) with data or CAN FD";
    return false;
  }
  size_t max = kCanMaxLen;
  if (!data.empty() && data[0] == '#') {
    if (f.error()) {
      error = "'" + std::string(s) + "': an error frame cannot be CAN FD";
      return false;
    }
    if (data.size() < 2 || hex_value(data[1]) < 0) {
      error = "'" + std::string(s) + "': CAN FD frame needs a flags nibble after '##'";
      return false;
    }
    const int fl = hex_value(data[1]);
    f.flags |= kCanFd;
    if ((fl & 1) != 0) f.flags |= kCanBrs;
    if ((fl & 2) != 0) f.flags |= kCanEsi;
    data = data.substr(2);
    max = kCanFdMaxLen;
  } else if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    if (f.error()) {  // accepted before as an invalid frame (found by tools/fuzz/candump)
      error = "'" + std::string(s) + "': an error frame cannot be a remote request";
      return false;
    }
    f.flags |= kCanRemote;
    if (data.size() == 2 && hex_value(data[1]) >= 0 && hex_value(data[1]) <= 8) {
      f.len = static_cast<uint8_t>(hex_value(data[1]));
    } else if (data.size() != 1) {
      error = "'" + std::string(s) + "': remote request takes at most a length digit 0..8";
      return false;
    }
    return true;
  }
  size_t n = 0;
  for (size_t i = 0; i < data.size();) {
    if (data[i] == '.') {
      ++i;
      continue;
    }
    if (data[i] == '_' ) break;  // classic DLC 9..15 suffix: length stays 8
    if (i + 1 >= data.size() || hex_value(data[i]) < 0 || hex_value(data[i + 1]) < 0) {
      error = "'" + std::string(s) + "': data must be hex byte pairs";
      return false;
    }
    if (n >= max) {
      error = "'" + std::string(s) + "': more than " + std::to_string(max) + " data bytes";
      return false;
    }
    f.data[n++] = static_cast<uint8_t>(hex_value(data[i]) << 4 | hex_value(data[i + 1]));
    i += 2;
  }
  f.len = static_cast<uint8_t>(n);
  if (f.fd() && !valid_fd_len(n)) {
    error = "'" + std::string(s) + "': " + std::to_string(n) +
            " bytes is not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)";
    return false;
  }
  if (f.error() && f.len != kCanMaxLen) {
    // canplayer sends what it is given; Keel's error frames always carry 8 bytes.
    f.len = kCanMaxLen;
  }
  return true;
}

std::optional<CandumpRecord> parse_candump_line(std::string_view line, std::string& error) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) {
    line.remove_suffix(1);
  }
  if (line.size() < 4 || line[0] != '(') {
    error = "expected '(seconds.microseconds) interface frame'";
    return std::nullopt;
  }
  const size_t close = line.find(')');
  if (close == std::string_view::npos) {
    error = "no ')' after the timestamp";
    return std::nullopt;
  }
  const std::string_view ts = line.substr(1, close - 1);
  const size_t dot = ts.find('.');
  if (dot == std::string_view::npos || dot == 0 || ts.size() - dot - 1 != 6) {
    error = "timestamp must be seconds.microseconds (6 digits)";
    return std::nullopt;
  }
  int64_t sec = 0;
  int64_t usec = 0;
  for (size_t i = 0; i < ts.size(); ++i) {
    if (i == dot) continue;
    if (ts[i] < '0' || ts[i] > '9') {
      error = "timestamp is not a number";
      return std::nullopt;
    }
    int64_t& t = i < dot ? sec : usec;
    t = t * 10 + (ts[i] - '0');
    // Seconds beyond what nanoseconds in an int64 hold (year 2262) are refused: the
    // accumulation and sec * 1e9 overflowed (undefined behaviour; found by tools/fuzz/candump).
    if (sec > kMaxCandumpSeconds) {
      error = "timestamp beyond " + std::to_string(kMaxCandumpSeconds) + " s";
      return std::nullopt;
    }
  }
  std::string_view rest = line.substr(close + 1);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  const size_t sp = rest.find(' ');
  if (sp == std::string_view::npos || sp == 0) {
    error = "expected an interface name and a frame after the timestamp";
    return std::nullopt;
  }
  CandumpRecord r;
  r.t_ns = sec * 1'000'000'000 + usec * 1000;
  r.iface = std::string(rest.substr(0, sp));
  std::string_view frame = rest.substr(sp + 1);
  std::string_view extra;  // candump may append " T"/" R" (tx/rx marker); Keel " bridged"
  const size_t end = frame.find(' ');
  if (end != std::string_view::npos) {
    extra = frame.substr(end + 1);
    frame = frame.substr(0, end);
  }
  if (!parse_cansend(frame, r.frame, error)) return std::nullopt;
  while (!extra.empty()) {
    const size_t e = extra.find(' ');
    const std::string_view word = extra.substr(0, e);
    if (word == "bridged") {
      if (!r.frame.error()) {
        error = "'bridged' marks an error frame from a remote bridge, not a data frame";
        return std::nullopt;
      }
      r.frame.flags = static_cast<uint8_t>(r.frame.flags | kCanBridged);
    }
    extra = e == std::string_view::npos ? std::string_view{} : extra.substr(e + 1);
  }
  return r;
}

bool read_candump_file(const std::string& path, std::vector<CandumpRecord>& out, std::string& error) {
  std::string text, why;
  if (!io::read_regular_file(path, io::kMaxCandumpFileBytes, "a candump capture", text, why)) {
    error = path + ": " + why;
    return false;
  }
  std::istringstream in(text);
  std::string line;
  uint32_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#') continue;
    std::string err;
    auto r = parse_candump_line(std::string_view(line).substr(a), err);
    if (!r) {
      error = path + ":" + std::to_string(n) + ": " + err;
      return false;
    }
    out.push_back(std::move(*r));
  }
  return true;
}

}  // namespace keel::hal
