#include "config/toml_reader.hpp"

#include <cstdio>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>
#include <utility>

#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include "io/regular_file.hpp"

namespace keel::config {
namespace {

std::vector<std::string_view> split_lines(std::string_view s) {
  std::vector<std::string_view> out;
  while (!s.empty()) {
    const size_t nl = s.find('\n');
    out.push_back(s.substr(0, nl));
    if (nl == std::string_view::npos) break;
    s.remove_prefix(nl + 1);
  }
  return out;
}

// A diagnostic is one line naming its place, but the text it quotes comes from the file:
// a string value holding "\n" (format = "a\nb"), or toml++'s parse error quoting what it
// stopped at ("saw 'fals\n'"), split it over lines naming nothing (both found by the
// key_file fuzz target). Control characters are escaped wherever a message is built.
std::string one_line(std::string_view what) {
  std::string out;
  out.reserve(what.size());
  for (const char c : what) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

void Diagnostics::append(const Diagnostics& other) {
  lines_.insert(lines_.end(), other.lines_.begin(), other.lines_.end());
  warnings_.insert(warnings_.end(), other.warnings_.begin(), other.warnings_.end());
}

void Diagnostics::add_line(std::string line) { lines_.push_back(std::move(line)); }

void Diagnostics::error(std::string_view file, uint32_t line, std::string_view key,
                        std::string_view what) {
  // A message that already names its place ("k.toml:8: station[0].key: ...", from a reader
  // that located it) is kept as it is: "k.toml:0: k.toml:8: ..." said the file twice.
  if (key.empty() && !file.empty() && what.size() > file.size() && what.substr(0, file.size()) == file &&
      what[file.size()] == ':') {
    std::string_view rest = what;
    for (const auto line_text : split_lines(rest)) lines_.push_back(one_line(line_text));
    return;
  }
  std::string s(file);
  s += ':';
  s += std::to_string(line);
  s += ": ";
  if (!key.empty()) {
    s += one_line(key);
    s += ": ";
  }
  s += one_line(what);
  lines_.push_back(std::move(s));
}

void Diagnostics::warning(std::string_view file, uint32_t line, std::string_view key,
                          std::string_view what) {
  std::string s(file);
  s += ':';
  s += std::to_string(line);
  s += ": ";
  if (!key.empty()) {
    s += one_line(key);
    s += ": ";
  }
  s += "warning: ";
  s += one_line(what);
  warnings_.push_back(std::move(s));
}

std::string Diagnostics::text() const {
  std::string out;
  for (const auto& l : lines_) {
    if (!out.empty()) out += '\n';
    out += l;
  }
  return out;
}

std::optional<std::string> read_file(const std::string& path, std::string& error) {
  std::string text;
  if (!io::read_regular_file(path, io::kMaxTextFileBytes, "a configuration file", text, error)) {
    return std::nullopt;
  }
  return text;
}

std::optional<std::string> read_file(const std::string& path) {
  std::string error;
  return read_file(path, error);
}

namespace {

const toml::table& tbl(const void* p) { return *static_cast<const toml::table*>(p); }

uint32_t line_of_node(const toml::node& n) { return n.source().begin.line; }

std::string fmt_num(double v) {
  std::ostringstream ss;
  ss.precision(10);
  ss << v;
  return ss.str();
}

std::string range_text(double min, double max) {
  return "allowed " + fmt_num(min) + " .. " + fmt_num(max);
}

std::optional<double> as_number(const toml::node& n) {
  if (auto v = n.as_floating_point()) return v->get();
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

}  // namespace

namespace {

// Three defects of toml++ 3.3.0 (Debian 12), found by the crew and scenario fuzz targets (issue 16):
//  - it asserts, aborting the process, when a table header's first key does not start
//    with a key character or a quote ("[.a]", "[[=", "[ [a]]", "[[[1]]]"; fixed upstream in
//    marzer/tomlplusplus#301): `keel check-config` of a file holding "[.a]" died of SIGABRT;
//  - it asserts too on a '}' inside an array where a value may stand ("x = [1, }]");
//  - a non-ASCII character where it looks for whitespace (outside strings and comments,
//    e.g. "z\u045Cm = 1") reaches TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace:
//    undefined behaviour (UBSan: "execution reached an unreachable program point").
// Every parse is screened first. TOML allows non-ASCII text only in strings and comments
// (and a leading byte-order mark), a header must start with a key and an array cannot
// hold a '}', so the screen refuses nothing valid; it follows strings, comments and
// brackets so that only the lines toml++ reads as table headers are checked. Returns the
// line and what is wrong, or nullopt.
// A backslash in a basic string at t[i]: toml++ 3.3.0 asks is_whitespace() of the
// character after it (and, in a multi-line string, of the first one after a line-ending
// backslash's run of whitespace), which runs into TOML_UNREACHABLE for some non-ASCII code
// points (U+FEEF: tools/fuzz/crew, issue 16). None is a valid escape; after a line-ending
// backslash one is valid TOML that this parser cannot read, so both are refused.
std::optional<std::string> escape_then_non_ascii(std::string_view t, size_t i, bool multi_line) {
  size_t j = i + 1;
  if (j < t.size() && static_cast<unsigned char>(t[j]) >= 0x80) {
    return std::string("an escape ('\\') followed by a non-ASCII character; allowed: \\b \\t \\n \\f \\r \\\" "
                       "\\\\ \\uXXXX \\UXXXXXXXX");
  }
  if (!multi_line) return std::nullopt;
  while (j < t.size() && (t[j] == ' ' || t[j] == '\t' || t[j] == '\r' || t[j] == '\n')) ++j;
  if (j > i + 1 && j < t.size() && static_cast<unsigned char>(t[j]) >= 0x80) {
    return std::string("a line-ending backslash followed by a non-ASCII character (not readable here: "
                       "escape it as \\uXXXX, or end the line without a backslash)");
  }
  return std::nullopt;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }
// What a bare TOML value is made of: digits, letters (true, inf, nan, 0x1F, 1e5, T, Z), _ + - . :
bool bare_value_char(char c) {
  return is_digit(c) || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == '+' || c == '-' ||
         c == '.' || c == ':';
}
// YYYY-MM-DD: the date part of a date-time whose time follows a space.
bool is_date(std::string_view s) {
  return s.size() == 10 && is_digit(s[0]) && is_digit(s[1]) && is_digit(s[2]) && is_digit(s[3]) && s[4] == '-' &&
         is_digit(s[5]) && is_digit(s[6]) && s[7] == '-' && is_digit(s[8]) && is_digit(s[9]);
}

std::optional<std::pair<uint32_t, std::string>> screen_toml(std::string_view t) {
  auto key_start = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '"' || c == '\'';
  };
  const size_t n = t.size();
  std::string open;  // the [ and { of values not yet closed, innermost last
  bool line_start = true;
  bool after_eq = false;  // a value is expected or being read (after '=' on this key/value line)
  char prev = '\n';       // the last character that was not a space or a tab
  uint32_t line = 1;
  for (size_t i = 0; i < n;) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      if (open.empty()) after_eq = false;
      prev = '\n';
      continue;
    }
    if (c == ' ' || c == '\t') {
      ++i;
      continue;
    }
    if (line_start && (c == ' ' || c == '\t' || c == '\r')) {
      ++i;
      continue;
    }
    if (line_start && open.empty() && c == '[') {
      size_t j = i + 1;
      if (j < n && t[j] == '[') ++j;
      while (j < n && (t[j] == ' ' || t[j] == '\t')) ++j;
      if (j >= n || !key_start(t[j])) {
        std::string what = "table header: expected a key (letters, digits, _ or -, or a quoted key) after '";
        what.append(t.substr(i, j - i));
        what += "'";
        return std::make_pair(line, what);
      }
      i = j;
      line_start = false;
      prev = '[';
      continue;
    }
    line_start = false;
    if (c == '#') {
      while (i < n && t[i] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      // A string starts a key or a value, nowhere else ("x=1'..." went on into undefined
      // behaviour in toml++ 3.3.0 when non-ASCII text followed: tools/fuzz/scenario).
      if (prev != '\n' && prev != '=' && prev != '[' && prev != '{' && prev != ',' && prev != '.') {
        char what[48];
        std::snprintf(what, sizeof what, prev > 0x20 && prev < 0x7f ? "a string after '%c'" : "a string after byte 0x%02x",
                      prev > 0x20 && prev < 0x7f ? prev : static_cast<unsigned char>(prev));
        return std::make_pair(line, std::string(what) + ", where no key or value can start");
      }
      // After '.', only in a dotted key (a."b"): in a value ("x = 30.\"\"\"\"...") toml++ 3.3.0
      // reads the quotes as part of the number and asks is_whitespace() of what follows,
      // which runs into TOML_UNREACHABLE for some non-ASCII code points (tools/fuzz/mission).
      if (prev == '.' && after_eq) {
        return std::make_pair(line, std::string("a string after '.' in a value, where no key or value can start"));
      }
      prev = c;
      const bool basic = c == '"';
      if (i + 2 < n && t[i + 1] == c && t[i + 2] == c) {  // multi-line string
        // Only a value can be one: where a key is expected, toml++ 3.3.0 reads on from here
        // into undefined behaviour (tools/fuzz/scenario), and this screen would skip the rest.
        const bool value_pos = after_eq || (!open.empty() && open.back() == '[');
        if (!value_pos) return std::make_pair(line, std::string("a multi-line string where a key is expected"));
        i += 3;
        while (i < n && !(t[i] == c && i + 2 < n && t[i + 1] == c && t[i + 2] == c)) {
          if (t[i] == '\n') ++line;
          if (basic && t[i] == '\\') {
            if (auto bad = escape_then_non_ascii(t, i, true)) return std::make_pair(line, *bad);
          }
          i += (basic && t[i] == '\\' && i + 1 < n && t[i + 1] != '\n') ? size_t{2} : size_t{1};
        }
        i = i + 3 < n ? i + 3 : n;
      } else {
        ++i;
        while (i < n && t[i] != c && t[i] != '\n') {
          if (basic && t[i] == '\\') {
            if (auto bad = escape_then_non_ascii(t, i, false)) return std::make_pair(line, *bad);
          }
          i += (basic && t[i] == '\\' && i + 1 < n && t[i + 1] != '\n') ? size_t{2} : size_t{1};
        }
        if (i < n && t[i] == c) ++i;
      }
      continue;
    }
    if (static_cast<unsigned char>(c) >= 0x80) {
      if (i == 0 && t.substr(0, 3) == "\xEF\xBB\xBF") {  // UTF-8 byte-order mark
        i = 3;
        line_start = true;
        continue;
      }
      return std::make_pair(line, std::string("non-ASCII character outside a string or comment"));
    }
    // A bare value (number, boolean, date, inf, nan) ends at a space, ',', ']', '}', '#' or the
    // line's end; only a date and a time may be separated by one space. toml++ 3.3.0 reads on
    // past anything else to classify the value and asks is_whitespace() of what it finds,
    // which runs into TOML_UNREACHABLE for some non-ASCII code points ("x =00\0\0={\"h\0" and
    // U+FCFF, tools/fuzz/key_file), and its date-time scan asserts on some sequences with a
    // space in them ("h_min_= 10-------- 0#$A0-- pr", tools/fuzz/mission).
    const bool value_pos = after_eq || (!open.empty() && open.back() == '[');
    if (value_pos && bare_value_char(c)) {
      size_t j = i;
      while (j < n && bare_value_char(t[j])) ++j;
      const std::string_view token = t.substr(i, j - i);
      size_t k = j;
      while (k < n && (t[k] == ' ' || t[k] == '\t')) ++k;
      const bool ends = k >= n || t[k] == '\n' || t[k] == '\r' || t[k] == ',' || t[k] == ']' || t[k] == '}' ||
                        t[k] == '#';
      // A quote or a non-ASCII byte right after the value: the checks above say what is wrong.
      const bool left_to_others = k < n && (t[k] == '"' || t[k] == '\'' || static_cast<unsigned char>(t[k]) >= 0x80);
      const bool date_time = k > j && is_date(token) && k + 2 < n && is_digit(t[k]) && is_digit(t[k + 1]) && t[k + 2] == ':';
      if (!ends && !left_to_others && !date_time) {
        std::string what = "after the value '";
        what.append(token.substr(0, 32));
        what += token.size() > 32 ? "...'" : "'";
        const auto u = static_cast<unsigned char>(t[k]);
        char next[32];
        std::snprintf(next, sizeof next, u > 0x20 && u < 0x7f ? " comes '%c'" : " comes byte 0x%02x", u);
        what += next;
        what += " (a value ends at a space, ',', ']', '}', '#' or the end of the line; only a date and a time may be "
                "separated by a space)";
        return std::make_pair(line, what);
      }
      prev = t[j - 1];
      i = j;
      continue;
    }
    prev = c;
    if (c == '=') {
      after_eq = true;
    } else if (c == '{' || (c == ',' && !open.empty() && open.back() == '{')) {
      after_eq = false;  // an inline table's key comes next
    }
    if (c == '[' || c == '{') {
      open.push_back(c);
    } else if ((c == ']' || c == '}') && !open.empty()) {
      if (c == '}' && open.back() == '[') {
        return std::make_pair(line, std::string("'}' inside an array (a value, ',' or ']' expected)"));
      }
      open.pop_back();
      if (c == '}') after_eq = true;  // the inline table was the value of the key before it
    }
    ++i;
  }
  return std::nullopt;
}

}  // namespace

struct Document::Impl {
  toml::table table;
};

Document::~Document() = default;

std::unique_ptr<Document> Document::parse_text(std::string text, const std::string& name,
                                               Diagnostics& diag) {
  if (auto bad = screen_toml(text)) {
    diag.error(name, bad->first, "", "TOML syntax error: " + bad->second);
    return nullptr;
  }
  auto result = toml::parse(text, name);
  if (!result) {
    const auto& err = result.error();
    diag.error(name, err.source().begin.line, "",
               "TOML syntax error: " + std::string(err.description()));
    return nullptr;
  }
  std::unique_ptr<Document> doc(new Document());
  doc->impl_ = std::make_unique<Impl>();
  doc->impl_->table = std::move(result).table();
  doc->text_ = std::move(text);
  doc->file_ = std::make_shared<const std::string>(name);
  doc->diag_ = &diag;
  return doc;
}

std::unique_ptr<Document> Document::parse_file(const std::string& path, Diagnostics& diag) {
  std::string why;
  auto text = read_file(path, why);
  if (!text) {
    diag.error(path, 0, "", why);
    return nullptr;
  }
  return parse_text(std::move(*text), path, diag);
}

Table Document::root() { return Table(&impl_->table, file_, "", 1, diag_); }

Table::Table(const void* node, std::shared_ptr<const std::string> file, std::string prefix,
             uint32_t line, Diagnostics* diag)
    : node_(node),
      file_(std::move(file)),
      prefix_(std::move(prefix)),
      line_(line),
      diag_(diag),
      read_(std::make_shared<std::set<std::string>>()) {}

const void* Table::get(std::string_view key) const { return tbl(node_).get(key); }

bool Table::has(std::string_view key) const { return get(key) != nullptr; }

bool Table::is_table(std::string_view key) const {
  auto n = static_cast<const toml::node*>(get(key));
  return n && n->is_table();
}

bool Table::is_array(std::string_view key) const {
  auto n = static_cast<const toml::node*>(get(key));
  return n && n->is_array();
}

uint32_t Table::line_of(std::string_view key) const {
  auto n = static_cast<const toml::node*>(get(key));
  return n ? line_of_node(*n) : line_;
}

std::string Table::path(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void Table::error(std::string_view key, std::string_view what) {
  diag_->error(*file_, line_of(key), path(key), what);
}

void Table::accept(std::string_view key) { read_->insert(std::string(key)); }

double Table::number(std::string_view key, double min, double max, std::optional<double> fallback) {
  accept(key);
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) {
    if (fallback) return *fallback;
    error(key, "missing (a number is required, " + range_text(min, max) + ")");
    return std::isfinite(min) ? min : 0.0;
  }
  auto v = as_number(*n);
  if (!v) {
    error(key, "must be a number");
    return fallback.value_or(0.0);
  }
  if (!std::isfinite(*v)) {
    error(key, "must be finite, got " + fmt_num(*v));
    return fallback.value_or(0.0);
  }
  if (*v < min || *v > max) {
    error(key, fmt_num(*v) + " is out of range, " + range_text(min, max));
    return fallback.value_or(*v < min ? min : max);
  }
  return *v;
}

int64_t Table::integer(std::string_view key, int64_t min, int64_t max,
                       std::optional<int64_t> fallback) {
  accept(key);
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) {
    if (fallback) return *fallback;
    error(key, "missing (an integer " + std::to_string(min) + " .. " + std::to_string(max) +
                   " is required)");
    return min;
  }
  auto i = n->as_integer();
  if (!i) {
    error(key, "must be an integer");
    return fallback.value_or(min);
  }
  if (i->get() < min || i->get() > max) {
    error(key, std::to_string(i->get()) + " is out of range, allowed " + std::to_string(min) +
                   " .. " + std::to_string(max));
    return fallback.value_or(i->get() < min ? min : max);
  }
  return i->get();
}

bool Table::boolean(std::string_view key, std::optional<bool> fallback) {
  accept(key);
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) {
    if (fallback) return *fallback;
    error(key, "missing (true or false is required)");
    return false;
  }
  auto b = n->as_boolean();
  if (!b) {
    error(key, "must be true or false");
    return fallback.value_or(false);
  }
  return b->get();
}

std::string Table::string(std::string_view key, std::optional<std::string> fallback) {
  accept(key);
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) {
    if (fallback) return *fallback;
    error(key, "missing (a string is required)");
    return {};
  }
  auto s = n->as_string();
  if (!s) {
    error(key, "must be a string");
    return fallback.value_or(std::string{});
  }
  return s->get();
}

size_t Table::choice(std::string_view key, const std::vector<std::string_view>& allowed,
                     std::optional<size_t> fallback) {
  std::string list;
  for (auto a : allowed) {
    if (!list.empty()) list += ", ";
    list += a;
  }
  if (!has(key) && fallback) {
    accept(key);
    return *fallback;
  }
  std::string v = string(key);
  for (size_t i = 0; i < allowed.size(); ++i) {
    if (allowed[i] == v) return i;
  }
  if (has(key) && static_cast<const toml::node*>(get(key))->is_string()) {
    error(key, "\"" + v + "\" is not one of: " + list);
  }
  return fallback.value_or(0);
}

std::vector<double> Table::numbers(std::string_view key, size_t min_count, size_t max_count,
                                   double min, double max) {
  accept(key);
  std::vector<double> out;
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) {
    if (min_count > 0) error(key, "missing (an array of numbers is required)");
    return out;
  }
  auto arr = n->as_array();
  if (!arr) {
    error(key, "must be an array of numbers");
    return out;
  }
  for (size_t i = 0; i < arr->size(); ++i) {
    auto v = as_number(*arr->get(i));
    std::string where = path(key) + "[" + std::to_string(i) + "]";
    if (!v) {
      diag_->error(*file_, line_of_node(*arr->get(i)), where, "must be a number");
      continue;
    }
    if (!std::isfinite(*v) || *v < min || *v > max) {
      diag_->error(*file_, line_of_node(*arr->get(i)), where,
                   fmt_num(*v) + " is out of range, " + range_text(min, max));
      continue;
    }
    out.push_back(*v);
  }
  if (arr->size() < min_count || arr->size() > max_count) {
    error(key, "has " + std::to_string(arr->size()) + " entries, allowed " +
                   std::to_string(min_count) + " .. " + std::to_string(max_count));
  }
  return out;
}

std::vector<std::string> Table::strings(std::string_view key, bool required) {
  accept(key);
  std::vector<std::string> out;
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) {
    if (required) error(key, "missing (an array of strings is required)");
    return out;
  }
  auto arr = n->as_array();
  if (!arr) {
    if (auto s = n->as_string()) {  // a single string is accepted as a one-entry array
      out.push_back(s->get());
      return out;
    }
    error(key, "must be an array of strings");
    return out;
  }
  for (size_t i = 0; i < arr->size(); ++i) {
    auto s = arr->get(i)->as_string();
    if (!s) {
      diag_->error(*file_, line_of_node(*arr->get(i)), path(key) + "[" + std::to_string(i) + "]",
                   "must be a string");
      continue;
    }
    out.push_back(s->get());
  }
  return out;
}

namespace {

// Validates the { value, unit, source } shape; returns the unit conversion or nullopt.
struct QuantityParts {
  const toml::node* value = nullptr;
  double to_si = 1.0;
  bool ok = false;
};

}  // namespace

static QuantityParts quantity_parts(Table& t, const toml::node* n, std::string_view key,
                                    Dimension dim, bool require_source) {
  QuantityParts q;
  if (!n) {
    t.error(key, std::string("missing (a quantity { value, unit = \"") +
                     std::string(si_name(dim)) + "\", source } is required)");
    return q;
  }
  auto qt = n->as_table();
  if (!qt) {
    t.error(key, std::string("must be a table { value, unit, source }; units allowed: ") +
                     accepted_units(dim));
    return q;
  }
  for (auto&& [k, v] : *qt) {
    if (k != "value" && k != "unit" && k != "source") {
      t.error(key, "unknown field \"" + std::string(k.str()) + "\" (allowed: value, unit, source)");
    }
  }
  auto unit_node = qt->get("unit");
  auto unit = unit_node ? unit_node->value<std::string>() : std::nullopt;
  if (!unit) {
    t.error(key, "missing unit (allowed: " + accepted_units(dim) + ")");
    return q;
  }
  auto info = find_unit(*unit);
  if (!info || info->dimension != dim) {
    t.error(key, "wrong unit \"" + *unit + "\" (allowed: " + accepted_units(dim) + ")");
    return q;
  }
  if (require_source) {
    auto src = qt->get("source");
    auto s = src ? src->value<std::string>() : std::nullopt;
    if (!s || s->empty()) {
      t.error(key, "missing source (quote where this value comes from)");
    }
  }
  q.value = qt->get("value");
  if (!q.value) {
    t.error(key, "missing value");
    return q;
  }
  q.to_si = info->to_si;
  q.ok = true;
  return q;
}

double Table::quantity(std::string_view key, Dimension dim, double min_si, double max_si,
                       bool require_source) {
  accept(key);
  auto n = static_cast<const toml::node*>(get(key));
  QuantityParts q = quantity_parts(*this, n, key, dim, require_source);
  if (!q.ok) return 0.0;
  auto v = as_number(*q.value);
  if (!v) {
    error(key, "value must be a number");
    return 0.0;
  }
  double si = *v * q.to_si;
  if (!std::isfinite(si)) {
    error(key, "value must be finite");
    return 0.0;
  }
  if (si < min_si || si > max_si) {
    error(key, fmt_num(si) + " " + std::string(si_name(dim)) + " is out of range, " +
                   range_text(min_si, max_si) + " " + std::string(si_name(dim)));
  }
  return si;
}

std::vector<double> Table::quantities(std::string_view key, Dimension dim, size_t min_count,
                                      size_t max_count, double min_si, double max_si,
                                      bool require_source) {
  accept(key);
  std::vector<double> out;
  auto n = static_cast<const toml::node*>(get(key));
  QuantityParts q = quantity_parts(*this, n, key, dim, require_source);
  if (!q.ok) return out;
  auto arr = q.value->as_array();
  if (!arr) {
    error(key, "value must be an array of numbers");
    return out;
  }
  for (size_t i = 0; i < arr->size(); ++i) {
    auto v = as_number(*arr->get(i));
    std::string where = path(key) + ".value[" + std::to_string(i) + "]";
    if (!v || !std::isfinite(*v * q.to_si)) {
      diag_->error(*file_, line_of_node(*arr->get(i)), where, "must be a finite number");
      continue;
    }
    double si = *v * q.to_si;
    if (si < min_si || si > max_si) {
      diag_->error(*file_, line_of_node(*arr->get(i)), where,
                   fmt_num(si) + " " + std::string(si_name(dim)) + " is out of range, " +
                       range_text(min_si, max_si));
    }
    out.push_back(si);
  }
  if (arr->size() < min_count || arr->size() > max_count) {
    error(key, "has " + std::to_string(arr->size()) + " entries, allowed " +
                   std::to_string(min_count) + " .. " + std::to_string(max_count));
  }
  return out;
}

std::string Table::source_of(std::string_view key) const {
  auto n = static_cast<const toml::node*>(get(key));
  if (!n || !n->is_table()) return {};
  auto src = n->as_table()->get("source");
  return src ? src->value<std::string>().value_or("") : std::string{};
}

std::optional<Table> Table::table(std::string_view key, bool required) {
  accept(key);
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) {
    if (required) error(key, "missing table [" + path(key) + "]");
    return std::nullopt;
  }
  auto t = n->as_table();
  if (!t) {
    error(key, "must be a table");
    return std::nullopt;
  }
  return Table(t, file_, path(key), line_of_node(*n), diag_);
}

std::vector<Table> Table::tables(std::string_view key) {
  accept(key);
  std::vector<Table> out;
  auto n = static_cast<const toml::node*>(get(key));
  if (!n) return out;
  auto arr = n->as_array();
  if (!arr) {
    error(key, "must be an array of tables [[" + path(key) + "]]");
    return out;
  }
  for (size_t i = 0; i < arr->size(); ++i) {
    auto t = arr->get(i)->as_table();
    std::string p = path(key) + "[" + std::to_string(i) + "]";
    if (!t) {
      diag_->error(*file_, line_of_node(*arr->get(i)), p, "must be a table");
      continue;
    }
    out.push_back(Table(t, file_, p, line_of_node(*arr->get(i)), diag_));
  }
  return out;
}

void Table::finish() {
  for (auto&& [k, v] : tbl(node_)) {
    std::string name(k.str());
    if (!read_->count(name)) {
      diag_->error(*file_, line_of_node(v), path(name), "unknown key");
    }
  }
}

}  // namespace keel::config

namespace keel::config {
namespace {

void merge_into(toml::table& base, const toml::table& over) {
  for (auto&& [k, v] : over) {
    auto* existing = base.get(k);
    if (existing && existing->is_table() && v.is_table()) {
      merge_into(*existing->as_table(), *v.as_table());
    } else {
      base.insert_or_assign(k, v);
    }
  }
}

std::string to_text(const toml::table& t) {
  std::ostringstream ss;
  ss << toml::toml_formatter(t, toml::format_flags::none);
  ss << '\n';
  return ss.str();
}

}  // namespace

std::optional<std::string> merge_toml(const std::string& base_text, const std::string& base_name,
                                      const std::string& override_text, Diagnostics& diag) {
  if (auto bad = screen_toml(base_text)) {
    diag.error(base_name, bad->first, "", "TOML syntax error: " + bad->second);
    return std::nullopt;
  }
  auto base = toml::parse(base_text, base_name);
  if (!base) {
    diag.error(base_name, base.error().source().begin.line, "",
               "TOML syntax error: " + std::string(base.error().description()));
    return std::nullopt;
  }
  if (override_text.empty()) return base_text;
  if (auto bad = screen_toml(override_text)) {
    diag.error("command line", bad->first, "", "bad override: " + bad->second);
    return std::nullopt;
  }
  auto over = toml::parse(override_text, std::string_view("command line"));
  if (!over) {
    diag.error("command line", over.error().source().begin.line, "",
               "bad override: " + std::string(over.error().description()));
    return std::nullopt;
  }
  toml::table merged = std::move(base).table();
  merge_into(merged, over.table());
  return to_text(merged);
}

std::optional<std::string> FileBundle::get(const std::string& path) {
  for (const auto& [p, text] : files_) {
    if (p == path) return text;
  }
  if (replay_) {
    last_error_ = "not in the recorded files";
    return std::nullopt;
  }
  auto text = read_file(path, last_error_);
  if (text) files_.emplace_back(path, *text);
  return text;
}

void FileBundle::put(const std::string& path, const std::string& text) {
  for (const auto& [p, t] : files_) {
    if (p == path) return;
  }
  files_.emplace_back(path, text);
}

std::string FileBundle::serialize(const std::string& config_text) const {
  toml::table t;
  t.insert("config", config_text);
  toml::table files;
  for (const auto& [p, text] : files_) files.insert(p, text);
  t.insert("files", std::move(files));
  return to_text(t);
}

std::optional<std::string> FileBundle::parse(const std::string& blob, std::string& error) {
  if (auto bad = screen_toml(blob)) {
    error = "input log header: line " + std::to_string(bad->first) + ": " + bad->second;
    return std::nullopt;
  }
  auto r = toml::parse(blob, std::string_view("input log header"));
  if (!r) {
    error = "input log header: " + one_line(r.error().description());
    return std::nullopt;
  }
  const toml::table& t = r.table();
  auto cfg = t["config"].value<std::string>();
  if (!cfg) {
    error = "input log header: no configuration";
    return std::nullopt;
  }
  files_.clear();
  if (auto files = t["files"].as_table()) {
    for (auto&& [k, v] : *files) {
      if (auto s = v.value<std::string>()) files_.emplace_back(std::string(k.str()), *s);
    }
  }
  replay_ = true;
  return cfg;
}

}  // namespace keel::config
