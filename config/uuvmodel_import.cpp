#include "config/uuvmodel_import.hpp"

#include <charconv>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include "dynamics/params.hpp"

namespace keel::config {
namespace {

struct Macro {
  bool function = false;
  std::vector<std::string> params;
  std::string body;
};

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string squeeze(const std::string& s) {
  std::string out;
  bool space = false;
  for (char ch : trim(s)) {
    if (std::isspace(static_cast<unsigned char>(ch))) {
      space = true;
      continue;
    }
    if (space && !out.empty()) out += ' ';
    space = false;
    out += ch;
  }
  return out;
}

// Removes // and /* */ comments, keeping line breaks so line numbers stay right.
std::string strip_comments(const std::string& in) {
  std::string out;
  out.reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] == '/' && i + 1 < in.size() && in[i + 1] == '/') {
      while (i < in.size() && in[i] != '\n') ++i;
      if (i < in.size()) out += '\n';
      continue;
    }
    if (in[i] == '/' && i + 1 < in.size() && in[i + 1] == '*') {
      i += 2;
      while (i + 1 < in.size() && !(in[i] == '*' && in[i + 1] == '/')) {
        if (in[i] == '\n') out += '\n';
        ++i;
      }
      ++i;
      continue;
    }
    out += in[i];
  }
  return out;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> lines;
  std::string cur;
  for (char ch : s) {
    if (ch == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  lines.push_back(cur);
  return lines;
}

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

class Evaluator {
 public:
  Evaluator(const std::map<std::string, double>& consts, const std::map<std::string, Macro>& macros)
      : consts_(consts), macros_(macros) {}

  // Evaluates `text` completely; false with `error` set on failure.
  bool eval(const std::string& text, double& out, std::string& error) {
    std::map<std::string, double> no_bindings;
    return eval_in(text, no_bindings, out, error, 0);
  }

 private:
  struct Cursor {
    const std::string& s;
    size_t i = 0;
    void skip() {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    }
    bool eat(char c) {
      skip();
      if (i < s.size() && s[i] == c) {
        ++i;
        return true;
      }
      return false;
    }
    [[nodiscard]] char peek() {
      skip();
      return i < s.size() ? s[i] : '\0';
    }
  };

  bool eval_in(const std::string& text, const std::map<std::string, double>& bind, double& out,
               std::string& error, int depth) {
    if (depth > 32) {
      error = "macro expansion too deep";
      return false;
    }
    Cursor c{text};
    if (!expr(c, bind, out, error, depth)) return false;
    if (c.peek() != '\0') {
      error = "unexpected \"" + text.substr(c.i) + "\" in \"" + squeeze(text) + "\"";
      return false;
    }
    return true;
  }

  bool expr(Cursor& c, const std::map<std::string, double>& b, double& out, std::string& e, int d) {
    if (!term(c, b, out, e, d)) return false;
    for (;;) {
      const char op = c.peek();
      if (op != '+' && op != '-') return true;
      ++c.i;
      double rhs = 0;
      if (!term(c, b, rhs, e, d)) return false;
      out = op == '+' ? out + rhs : out - rhs;
    }
  }
  bool term(Cursor& c, const std::map<std::string, double>& b, double& out, std::string& e, int d) {
    if (!unary(c, b, out, e, d)) return false;
    for (;;) {
      const char op = c.peek();
      if (op != '*' && op != '/') return true;
      ++c.i;
      double rhs = 0;
      if (!unary(c, b, rhs, e, d)) return false;
      if (op == '/' && rhs == 0.0) {
        e = "division by zero";
        return false;
      }
      out = op == '*' ? out * rhs : out / rhs;
    }
  }
  bool unary(Cursor& c, const std::map<std::string, double>& b, double& out, std::string& e, int d) {
    if (c.eat('-')) {
      if (!unary(c, b, out, e, d)) return false;
      out = -out;
      return true;
    }
    if (c.eat('+')) return unary(c, b, out, e, d);
    return primary(c, b, out, e, d);
  }
  bool primary(Cursor& c, const std::map<std::string, double>& b, double& out, std::string& e,
               int d) {
    const char ch = c.peek();
    if (ch == '(') {
      ++c.i;
      if (!expr(c, b, out, e, d)) return false;
      if (!c.eat(')')) {
        e = "missing ')'";
        return false;
      }
      return true;
    }
    if (std::isdigit(static_cast<unsigned char>(ch)) || ch == '.') {
      const char* first = c.s.data() + c.i;
      const char* last = c.s.data() + c.s.size();
      auto [p, ec] = std::from_chars(first, last, out);
      if (ec != std::errc()) {
        e = "bad number";
        return false;
      }
      c.i = static_cast<size_t>(p - c.s.data());
      return true;
    }
    if (!ident_start(ch)) {
      e = ch ? std::string("unexpected '") + ch + "'" : std::string("expression ends early");
      return false;
    }
    size_t j = c.i;
    while (j < c.s.size() && ident_char(c.s[j])) ++j;
    const std::string name = c.s.substr(c.i, j - c.i);
    c.i = j;
    if (auto it = b.find(name); it != b.end()) {
      out = it->second;
      return true;
    }
    if (name == "TRUE") {
      out = 1.0;
      return true;
    }
    if (name == "FALSE") {
      out = 0.0;
      return true;
    }
    if (auto it = consts_.find(name); it != consts_.end()) {
      out = it->second;
      return true;
    }
    auto m = macros_.find(name);
    if (m == macros_.end()) {
      e = "unknown name \"" + name + "\"";
      return false;
    }
    if (!m->second.function) return eval_in(m->second.body, b, out, e, d + 1);
    if (!c.eat('(')) {
      e = "macro " + name + " needs arguments";
      return false;
    }
    std::vector<double> args;
    if (!c.eat(')')) {
      for (;;) {
        double a = 0;
        if (!expr(c, b, a, e, d)) return false;
        args.push_back(a);
        if (c.eat(')')) break;
        if (!c.eat(',')) {
          e = "expected ',' or ')' in the arguments of " + name;
          return false;
        }
      }
    }
    if (args.size() != m->second.params.size()) {
      e = "macro " + name + " takes " + std::to_string(m->second.params.size()) + " argument(s)";
      return false;
    }
    std::map<std::string, double> inner = b;
    for (size_t k = 0; k < args.size(); ++k) inner[m->second.params[k]] = args[k];
    return eval_in(m->second.body, inner, out, e, d + 1);
  }

  const std::map<std::string, double>& consts_;
  const std::map<std::string, Macro>& macros_;
};

// Splits "a, b, c" at top-level commas.
std::vector<std::string> split_top(const std::string& s) {
  std::vector<std::string> out;
  int depth = 0;
  std::string cur;
  for (char ch : s) {
    if (ch == '(') ++depth;
    if (ch == ')') --depth;
    if (ch == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += ch;
  }
  if (!trim(cur).empty()) out.push_back(cur);
  return out;
}

}  // namespace

const UuvValue* UuvModel::find(const std::string& name) const {
  for (const auto& v : values) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

UuvModel parse_uuvmodel(const std::string& text, const std::string& name, UuvBranch branch,
                        Diagnostics& diag) {
  UuvModel model;
  const std::vector<std::string> raw = split_lines(text);
  const std::vector<std::string> lines = split_lines(strip_comments(text));
  std::map<std::string, double> consts;
  std::map<std::string, Macro> macros;
  std::map<std::string, std::string> macro_lines;  // raw #define text, for sources
  std::vector<std::string> defined;
  if (branch == UuvBranch::kBritish) defined.push_back("SI");
  struct Cond {
    bool parent_active;
    bool taken;
    bool else_seen;
    uint32_t line;
  };
  std::vector<Cond> conds;
  auto active = [&] { return conds.empty() || (conds.back().parent_active && conds.back().taken); };
  auto is_defined = [&](const std::string& n) {
    if (macros.count(n)) return true;
    for (const auto& d : defined) {
      if (d == n) return true;
    }
    return false;
  };
  auto err = [&](uint32_t line, const std::string& what) { diag.error(name, line, "", what); };

  std::string stmt;
  uint32_t stmt_line = 0;
  auto process = [&](const std::string& s0, uint32_t line) {
    const std::string s = trim(s0);
    if (s.empty()) return;
    std::istringstream in(s);
    std::string w1;
    in >> w1;
    const bool is_const = w1 == "const";
    std::string type = w1;
    if (is_const) in >> type;
    if (type != "double" && type != "int") {
      err(line, "not a definition: \"" + squeeze(s) + "\"");
      return;
    }
    std::string rest;
    std::getline(in, rest, '\0');
    rest = trim(rest);
    size_t j = 0;
    while (j < rest.size() && ident_char(rest[j])) ++j;
    const std::string var = rest.substr(0, j);
    if (var.empty() || !ident_start(var[0])) {
      err(line, "expected a name in \"" + squeeze(s) + "\"");
      return;
    }
    std::string after = trim(rest.substr(j));
    Evaluator ev(consts, macros);
    std::string quote = squeeze(raw[line - 1]);
    if (!after.empty() && after[0] == '[') {  // array
      const size_t close = after.find(']');
      const size_t open = after.find('{');
      const size_t end = after.rfind('}');
      if (close == std::string::npos || open == std::string::npos || end == std::string::npos ||
          end < open) {
        err(line, "malformed array definition of " + var);
        return;
      }
      double count = 0;
      std::string e;
      const std::string count_text = trim(after.substr(1, close - 1));
      if (!count_text.empty() && !ev.eval(count_text, count, e)) {
        err(line, var + ": array size: " + e);
        return;
      }
      UuvValue v;
      v.name = var;
      v.is_array = true;
      v.line = line;
      // Quote the macros the elements use.
      std::string used;
      for (const auto& [mname, mtext] : macro_lines) {
        if (after.find(mname) != std::string::npos) used += "; " + mtext;
      }
      v.text = quote + " ... }" + used;
      for (const auto& item : split_top(after.substr(open + 1, end - open - 1))) {
        double x = 0;
        if (!ev.eval(item, x, e)) {
          err(line, var + ": " + e);
          return;
        }
        v.values.push_back(x);
      }
      if (!count_text.empty() && static_cast<double>(v.values.size()) != count) {
        err(line, var + ": " + std::to_string(v.values.size()) + " initialisers for [" +
                      count_text + "] = " + std::to_string(static_cast<long>(count)));
        return;
      }
      model.values.push_back(std::move(v));
      return;
    }
    if (after.empty() || after[0] == ',') return;  // "double a, b;": state variables, no value
    if (after[0] != '=') {
      err(line, "expected '=' after " + var);
      return;
    }
    double x = 0;
    std::string e;
    if (!ev.eval(after.substr(1), x, e)) {
      err(line, var + ": " + e);
      return;
    }
    if (!std::isfinite(x)) {
      err(line, var + ": value is not finite");
      return;
    }
    if (!is_const) return;  // a run-time variable with an initial value (surface_length)
    if (consts.count(var)) {
      err(line, var + " is defined twice");
      return;
    }
    consts[var] = x;
    UuvValue v;
    v.name = var;
    v.values.push_back(x);
    v.line = line;
    v.text = quote;
    model.values.push_back(std::move(v));
  };

  for (size_t li = 0; li < lines.size(); ++li) {
    const auto line_no = static_cast<uint32_t>(li + 1);
    const std::string l = trim(lines[li]);
    if (!l.empty() && l[0] == '#') {
      std::istringstream in(l.substr(1));
      std::string dir;
      in >> dir;
      std::string arg;
      in >> arg;
      if (dir == "ifndef" || dir == "ifdef") {
        const bool def = is_defined(arg);
        conds.push_back({active(), dir == "ifdef" ? def : !def, false, line_no});
      } else if (dir == "else") {
        if (conds.empty() || conds.back().else_seen) {
          err(line_no, "#else without #if");
          continue;
        }
        conds.back().taken = !conds.back().taken;
        conds.back().else_seen = true;
      } else if (dir == "endif") {
        if (conds.empty()) {
          err(line_no, "#endif without #if");
          continue;
        }
        conds.pop_back();
      } else if (!active()) {
        continue;
      } else if (dir == "define") {
        const std::string after_hash = trim(l.substr(l.find("define") + 6));
        size_t j = 0;
        while (j < after_hash.size() && ident_char(after_hash[j])) ++j;
        Macro m;
        const std::string mname = after_hash.substr(0, j);
        std::string body = after_hash.substr(j);
        if (!body.empty() && body[0] == '(') {
          const size_t close = body.find(')');
          if (close == std::string::npos) {
            err(line_no, "malformed macro " + mname);
            continue;
          }
          m.function = true;
          for (const auto& p : split_top(body.substr(1, close - 1))) m.params.push_back(trim(p));
          body = body.substr(close + 1);
        }
        m.body = trim(body);
        macros[mname] = m;
        macro_lines[mname] = squeeze(raw[li]);
      } else if (dir == "undef") {
        const size_t paren = arg.find('(');
        const std::string mname = paren == std::string::npos ? arg : arg.substr(0, paren);
        macros.erase(mname);
        macro_lines.erase(mname);
      } else {
        err(line_no, "unsupported directive #" + dir);
      }
      continue;
    }
    if (!active()) continue;
    for (char ch : lines[li]) {
      if (ch == ';') {
        process(stmt, stmt_line ? stmt_line : line_no);
        stmt.clear();
        stmt_line = 0;
        continue;
      }
      if (stmt_line == 0 && !std::isspace(static_cast<unsigned char>(ch))) stmt_line = line_no;
      stmt += ch;
    }
    stmt += '\n';
  }
  if (!trim(stmt).empty()) err(stmt_line, "definition without ';' at the end of the file");
  if (!conds.empty()) err(conds.back().line, "#if without #endif");
  return model;
}

namespace {

// The unit of each scalar in each branch (the legacy files' comments, made explicit).
struct UnitOf {
  const char* name;
  const char* british;
  const char* si;
};
constexpr UnitOf kUnits[] = {
    {"Weight", "lb", "N"},
    {"Buoyancy", "lb", "N"},
    {"MBT_Weight", "lb", "N"},
    {"L", "ft", "m"},
    {"g", "ft/s^2", "m/s^2"},
    {"rho", "slug/ft^3", "kg/m^3"},
    {"m", "slug", "kg"},
    {"I_x", "lbf*ft*s^2", "kg*m^2"},
    {"I_y", "lbf*ft*s^2", "kg*m^2"},
    {"I_z", "lbf*ft*s^2", "kg*m^2"},
    {"I_xy", "lbf*ft*s^2", "kg*m^2"},
    {"I_xz", "lbf*ft*s^2", "kg*m^2"},
    {"I_yz", "lbf*ft*s^2", "kg*m^2"},
    {"x_G", "ft", "m"},
    {"y_G", "ft", "m"},
    {"z_G", "ft", "m"},
    {"x_B", "ft", "m"},
    {"y_B", "ft", "m"},
    {"z_B", "ft", "m"},
    {"x_bow_vertical", "ft", "m"},
    {"x_stern_vertical", "ft", "m"},
    {"x_bow_lateral", "ft", "m"},
    {"x_stern_lateral", "ft", "m"},
    {"y_port_propeller", "ft", "m"},
    {"y_stbd_propeller", "ft", "m"},
    {"x_rb", "ft", "m"},
    {"x_rs", "ft", "m"},
    {"H", "ft", "m"},
    {"nose_length", "ft", "m"},
    {"THRUSTERS", "1", "1"},
    {"speed_per_rpm", "(ft/s)/rpm", "(ft/s)/rpm"},
    {"MAX_RPM", "rpm", "rpm"},
    {"cross_sections", "1", "1"},
};

std::string num(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? p : buf);
  // TOML floats need a '.' or an exponent.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Bytes of the well-formed UTF-8 sequence starting at s[i] (RFC 3629: no overlong forms,
// no surrogates, nothing above U+10FFFF), 0 when there is none.
size_t utf8_sequence(const std::string& s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // bounds of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size() || b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k) {
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  }
  return n;
}

// A TOML basic string of `s`: quotes and backslashes escaped, a tab as a space, other
// control characters as \u00XX, and bytes that are not UTF-8 as U+FFFD. The definition
// text of a legacy file went in raw before, so a stray byte in a .H comment made the
// written vehicle file invalid TOML (found by tools/fuzz/uuvmodel, issue 16).
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (size_t i = 0; i < s.size();) {
    const auto ch = static_cast<unsigned char>(s[i]);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
      ++i;
    } else if (ch == '\t') {
      out += ' ';
      ++i;
    } else if (ch < 0x20 || ch == 0x7F) {
      static constexpr char kHex[] = "0123456789ABCDEF";
      out += "\\u00";
      out += kHex[ch >> 4];
      out += kHex[ch & 0x0F];
      ++i;
    } else if (ch < 0x80) {
      out += static_cast<char>(ch);
      ++i;
    } else if (const size_t n = utf8_sequence(s, i); n > 0) {
      out.append(s, i, n);
      i += n;
    } else {
      out += "\\uFFFD";
      ++i;
    }
  }
  return out + "\"";
}

}  // namespace

std::string uuvmodel_to_vehicle_toml(const UuvModel& model, const std::string& vehicle_name,
                                     const std::string& label, UuvBranch branch, Diagnostics& diag) {
  std::ostringstream o;
  const bool si = branch == UuvBranch::kSi;
  auto scalar = [&](const char* key, double& out) {
    const UuvValue* v = model.find(key);
    if (!v || v->is_array) {
      diag.error(label, 0, key, "not defined in the imported file");
      out = 0.0;
      return false;
    }
    out = v->values[0];
    return true;
  };
  double L = 0, weight = 0, H = 0, max_rpm = 0;
  (void)scalar("L", L);
  (void)scalar("Weight", weight);
  (void)scalar("H", H);
  (void)scalar("MAX_RPM", max_rpm);
  const char* len_unit = si ? "m" : "ft";
  const char* force_unit = si ? "N" : "lb";

  o << "# Keel vehicle file written by `keel import-uuvmodel` from " << label << ".\n"
    << "# [appendix] and [stations] hold every value of the legacy file, in its units, each\n"
    << "# quoting its definition. [tanks], [actuators] and [integrator] are Keel's additions\n"
    << "# (the legacy files have none): estimates, each source giving its reasoning.\n\n"
    << "[vehicle]\n"
    << "name = " << toml_string(vehicle_name) << "\n"
    << "origin = " << toml_string(label + (si ? ", SI branch" : ", British-units branch")) << "\n\n"
    << "[appendix]\n";
  std::vector<std::string> written;
  auto is_coefficient = [](const std::string& n) {
    for (const auto& ci : dynamics::kCoefficientInfo) {
      if (ci.name == n) return true;
    }
    return false;
  };
  for (const auto& v : model.values) {
    if (v.is_array) continue;
    const char* unit = nullptr;
    for (const auto& u : kUnits) {
      if (v.name == u.name) unit = si ? u.si : u.british;
    }
    if (!unit && is_coefficient(v.name)) unit = "1";
    if (!unit) {
      diag.error(label, v.line, v.name, "no Keel meaning for this definition (unknown name)");
      continue;
    }
    o << v.name << " = { value = " << num(v.values[0]) << ", unit = \"" << unit
      << "\", source = " << toml_string(label + " line " + std::to_string(v.line) + ": " + v.text)
      << " }\n";
    written.push_back(v.name);
  }
  o << "\n[stations]\n";
  for (const char* key : {"xx", "hh", "bb"}) {
    const UuvValue* v = model.find(key);
    if (!v || !v->is_array) {
      diag.error(label, 0, key, "station array not defined in the imported file");
      continue;
    }
    o << key << " = { unit = \"ft\", source = "
      << toml_string(label + " line " + std::to_string(v->line) + ": " + v->text + " (all units FEET)")
      << ", value = [";
    for (size_t i = 0; i < v->values.size(); ++i) o << (i ? ", " : "") << num(v->values[i]);
    o << "] }\n";
  }

  // Keel's additions. The reasoning is in the source strings (and the decision note).
  const double tank = 0.065 * weight;
  o << "\n# Main ballast tanks: the legacy file has MBT_Weight = 0 (no tanks). Estimates.\n"
    << "[tanks]\n"
    << "fwd_capacity = { value = " << num(tank) << ", unit = \"" << force_unit
    << "\", source = \"estimate: 6.5 % of Weight per tank, 13 % reserve buoyancy in all (a Los Angeles class boat displaces about 6000 t surfaced, 6900 t submerged)\" }\n"
    << "aft_capacity = { value = " << num(tank) << ", unit = \"" << force_unit
    << "\", source = \"estimate: equal to the forward tank, so the boat surfaces level\" }\n"
    << "fwd_x = { value = " << num(0.36 * L) << ", unit = \"" << len_unit
    << "\", source = \"estimate: 0.36 L forward of the body origin (bow tanks outside the pressure hull)\" }\n"
    << "aft_x = { value = " << num(-0.36 * L) << ", unit = \"" << len_unit
    << "\", source = \"estimate: 0.36 L aft, symmetric with the forward tanks so the CG does not move along x\" }\n"
    << "z = { value = 0.0, unit = \"" << len_unit
    << "\", source = \"estimate: tank water on the hull axis\" }\n"
    << "flood_rate = { value = 0.016666666666666666, unit = \"1/s\", source = \"estimate: vents open, a tank floods in 60 s\" }\n"
    << "blow_rate_surface = { value = 0.25, unit = \"1/s\", source = \"estimate: an emergency blow empties a tank in 4 s at surface pressure; at depth z the rate is scaled by p0 / (p0 + rho g z) (the air must displace water at sea pressure): about 24 s at 50 m\" }\n"
    << "atmosphere = { value = 101325.0, unit = \"Pa\", source = \"standard atmosphere\" }\n";
  o << "\n# Actuators: the legacy file asks for them (\"add clamp values for planes, rudders and\n"
    << "# propulsors\") but has none. Estimates.\n"
    << "[actuators]\n"
    << "rudder_limit = { value = 30.0, unit = \"deg\", source = \"estimate: the rudder_deg control range (kernel/control_fields.hpp)\" }\n"
    << "rudder_rate = { value = 4.0, unit = \"deg/s\", source = \"estimate: hydraulic control surfaces move at a few degrees per second\" }\n"
    << "stern_planes_limit = { value = 25.0, unit = \"deg\", source = \"estimate: the stern_planes_deg control range\" }\n"
    << "stern_planes_rate = { value = 4.0, unit = \"deg/s\", source = \"estimate: as the rudder\" }\n"
    << "fairwater_planes_limit = { value = 25.0, unit = \"deg\", source = \"estimate: the fairwater_planes_deg control range\" }\n"
    << "fairwater_planes_rate = { value = 4.0, unit = \"deg/s\", source = \"estimate: as the rudder\" }\n"
    << "shaft_time_constant = { value = " << num(std::max(1.0, std::round((si ? L / 0.3048 : L) / 36.0)))
    << ", unit = \"s\", source = \"estimate: first-order shaft lag, about L/36 s with L in ft (10 s for a 360 ft boat), at least 1 s\" }\n"
    << "eot_rpm = { unit = \"rpm\", value = [0.0, " << num(0.15 * max_rpm) << ", " << num(0.3 * max_rpm)
    << ", " << num(0.5 * max_rpm) << ", " << num(0.75 * max_rpm) << ", " << num(max_rpm) << ", "
    << num(-0.15 * max_rpm) << ", " << num(-0.3 * max_rpm) << ", " << num(-0.5 * max_rpm)
    << "], source = \"estimate: engine order telegraph stop, ahead 1/3, 2/3, standard, full, flank, back 1/3, 2/3, full as 0, 15, 30, 50, 75, 100, -15, -30, -50 % of MAX_RPM\" }\n";
  o << "\n[integrator]\n"
    << "max_step = { value = 0.025, unit = \"s\", source = \"Keel: RK4 sub-step bound; 4 sub-steps per 10 Hz tick (docs/decisions/003-hydrodynamics-integrator-buoyancy.md)\" }\n";
  o << "\n# Free surface: the deep-water coefficients have no wave-radiation damping. Estimate.\n"
    << "[surface]\n"
    << "damping_ratio = { value = 0.2, unit = \"1\", source = \"estimate: wave-radiation damping of the hull where it pierces the surface, 20 % of critical in heave (typical of ship hulls, 0.1 .. 0.3); without it a surfaced boat heaves for tens of minutes\" }\n";
  (void)H;
  return o.str();
}

}  // namespace keel::config
