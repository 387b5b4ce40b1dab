// Configuration errors name file:line and key, say what is wrong and what is allowed,
// and every problem in a file is reported at once.
#include <CppUTest/TestHarness.h>

#include <string>

#include "config/toml_reader.hpp"

using namespace keel::config;

namespace {

bool has_line(const Diagnostics& d, const std::string& needle) {
  for (const auto& l : d.lines()) {
    if (l.find(needle) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST_GROUP(TomlReader) {
  Diagnostics diag;
};

TEST(TomlReader, QuantitiesComeBackInSIWithTheirSource) {
  auto doc = Document::parse_text(
      "L = { value = 14.2917, unit = \"ft\", source = \"Appendix A: L = 14.2917\" }\n"
      "W = { value = 1556.2363, unit = \"lb\", source = \"Appendix A: Weight\" }\n",
      "v.toml", diag);
  CHECK(doc != nullptr);
  Table t = doc->root();
  DOUBLES_EQUAL(14.2917 * 0.3048, t.quantity("L", Dimension::kLength, 0, 1000, true), 1e-12);
  DOUBLES_EQUAL(1556.2363 * 4.4482216152605, t.quantity("W", Dimension::kForce, 0, 1e9, true), 1e-9);
  STRCMP_EQUAL("Appendix A: L = 14.2917", t.source_of("L").c_str());
  t.finish();
  CHECK_TEXT(diag.ok(), diag.text().c_str());
}

TEST(TomlReader, EveryProblemIsReportedWithFileLineAndKey) {
  auto doc = Document::parse_text(
      "[hull]\n"
      "L = { value = 14.2, unit = \"kg\", source = \"x\" }\n"   // line 2: wrong unit
      "H = { value = 1.0, unit = \"ft\" }\n"                   // line 3: no source
      "rate_hz = 5000\n"                                        // line 4: out of range
      "surprise = 1\n",                                         // line 5: unknown key
      "bad.toml", diag);
  CHECK(doc != nullptr);
  auto hull = doc->root().table("hull");
  CHECK(hull.has_value());
  (void)hull->quantity("L", Dimension::kLength, 0, 1000, true);
  (void)hull->quantity("H", Dimension::kLength, 0, 1000, true);
  (void)hull->number("rate_hz", 10, 1000);
  (void)hull->number("missing_one", 0, 1);
  hull->finish();
  CHECK_EQUAL(5u, diag.lines().size());
  CHECK_TEXT(has_line(diag, "bad.toml:2: hull.L: wrong unit \"kg\" (allowed: m, ft, in, km, nmi)"), diag.text().c_str());
  CHECK_TEXT(has_line(diag, "bad.toml:3: hull.H: missing source"), diag.text().c_str());
  CHECK_TEXT(has_line(diag, "bad.toml:4: hull.rate_hz: 5000 is out of range, allowed 10 .. 1000"), diag.text().c_str());
  CHECK_TEXT(has_line(diag, "bad.toml:1: hull.missing_one: missing"), diag.text().c_str());
  CHECK_TEXT(has_line(diag, "bad.toml:5: hull.surprise: unknown key"), diag.text().c_str());
}

TEST(TomlReader, NonFiniteValuesAreRefused) {
  auto doc = Document::parse_text("x = nan\ny = { value = inf, unit = \"m\", source = \"s\" }\n", "n.toml", diag);
  Table t = doc->root();
  (void)t.number("x", -1e9, 1e9);
  (void)t.quantity("y", Dimension::kLength, -1e9, 1e9, true);
  CHECK_TEXT(has_line(diag, "n.toml:1: x: must be finite"), diag.text().c_str());
  CHECK_TEXT(has_line(diag, "n.toml:2: y: value must be finite"), diag.text().c_str());
}

TEST(TomlReader, SyntaxErrorsNameTheLine) {
  auto doc = Document::parse_text("a = 1\nb = = 2\n", "syntax.toml", diag);
  CHECK(doc == nullptr);
  CHECK_TEXT(has_line(diag, "syntax.toml:2: TOML syntax error"), diag.text().c_str());
}

// Regression (tools/fuzz/crew, issue 16): toml++ 3.3.0 aborted the process on a table
// header whose first key starts with another character ("[.a]"); every parse is screened.
TEST(TomlReader, ATableHeaderWithoutAKeyIsASyntaxErrorNotAnAbort) {
  for (const char* text : {"[.a]\n", "x = 1\n[[=]]\n", "[ [a]]\n", "[[[1]]]\n", "[", "a = 1\n  [\n"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "h.toml", d) == nullptr, text);
    CHECK_TEXT(d.lines().size() == 1 && d.lines()[0].rfind("h.toml:", 0) == 0, d.text().c_str());
    Diagnostics m;
    CHECK_TEXT(!merge_toml(text, "base", "", m).has_value(), text);
    CHECK_TEXT(!merge_toml("a = 1\n", "base", text, m).has_value(), text);
  }
  CHECK_TEXT(has_line([] {
    Diagnostics d;
    (void)Document::parse_text("a = 1\n\n[.a]\n", "h.toml", d);
    return d;
  }(), "h.toml:3: TOML syntax error: table header"), "line of the header");
  // Brackets inside values, strings and comments are not headers; valid headers parse.
  auto doc = Document::parse_text(
      "x = [\n  [ 1, 2 ],\n  [\n  ],\n]\ns = \"\"\"\n[.not a header\n\"\"\"\nt = '[.'  # [.\n"
      "[ a . b ]\n[[ \"q\" ]]\n['l']\n[_x-1]\n",
      "ok.toml", diag);
  CHECK_TEXT(doc != nullptr, diag.text().c_str());
  // Regression (tools/fuzz/crew): a non-ASCII character outside a string or comment reached
  // TOML_UNREACHABLE in toml++; it is a syntax error (inside strings and comments it is text).
  for (const char* text : {"z\xd1\x9cm = 1\n", "a = 1 \xd1\x9c\n", "[a\xe3\x80\x80]\n", "\xc2\xa0" "a = 1\n"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "u.toml", d) == nullptr, text);
    CHECK_TEXT(has_line(d, "u.toml:1: TOML syntax error: non-ASCII character"), d.text().c_str());
  }
  Diagnostics u;
  auto utf8 = Document::parse_text(
      "\xef\xbb\xbf# \xd1\x9c\na = \"\xd1\x9c\" # \xe3\x80\x80\nb = '''\n\xd1\x9c'''\n", "u.toml", u);
  CHECK_TEXT(utf8 != nullptr, u.text().c_str());
  CHECK_EQUAL(std::string("\xd1\x9c"), utf8->root().string("a"));
  // Regression (tools/fuzz/scenario): "x =[}" asserted in toml++'s parse_value.
  for (const char* text : {"x =[}[#on\n", "x = [1, }]\n", "x = {b = [}]}\n", "x = [ # c\n } ]\n"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "a.toml", d) == nullptr, text);
    CHECK_TEXT(d.lines().size() == 1 && d.lines()[0].rfind("a.toml:", 0) == 0 &&
                   has_line(d, "TOML syntax error: '}' inside an array"),
               d.text().c_str());
  }
  Diagnostics nested;
  CHECK_TEXT(Document::parse_text("x = [{a = [1, {b = 2}]}, {c = \"}\"}]\n", "a.toml", nested) != nullptr,
             nested.text().c_str());
  // Regression (tools/fuzz/scenario): ''' where a key is expected read on into
  // undefined behaviour in toml++; a multi-line string is only ever a value.
  for (const char* text : {"'''a''' = 1\n", "t = {a = 1, \"\"\"b\"\"\" = 2}\n"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "k.toml", d) == nullptr, text);
    CHECK_TEXT(has_line(d, "TOML syntax error: a multi-line string where a key is expected"), d.text().c_str());
  }
  // ... and a string right after a value ("x=1'" then non-ASCII text: the same UB).
  for (const char* text : {"x=1'\xc6\x8c", "x = 1 'a'\n", "x = 1\n\x11'''s\n\xde\n", "[a] 'b'\n"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "q.toml", d) == nullptr, text);
    CHECK_TEXT(has_line(d, "where no key or value can start"), d.text().c_str());
  }
  Diagnostics ml;
  CHECK_TEXT(Document::parse_text("a = '''x'''\nb = [\"\"\"y\"\"\", '''z''']\nc = {d = '''w'''}\ne = 1\n",
                                  "ml.toml", ml) != nullptr,
             ml.text().c_str());
  std::string err;
  FileBundle files;
  CHECK(!files.parse("[.x]\n", err).has_value());
  CHECK_TEXT(err.find("input log header: line 1: table header") == 0, err.c_str());
}

TEST(TomlReader, ChoicesListWhatIsAllowed) {
  auto doc = Document::parse_text("eot = \"warp\"\n", "c.toml", diag);
  Table t = doc->root();
  (void)t.choice("eot", {"stop", "ahead_full"});
  CHECK_TEXT(has_line(diag, "c.toml:1: eot: \"warp\" is not one of: stop, ahead_full"), diag.text().c_str());
}

TEST(TomlReader, OverridesMergeOverTheBase) {
  auto merged = merge_toml("[kernel]\nrate_hz = 50\nmax_catchup_ticks = 3\n", "base", "kernel.rate_hz = 100\n", diag);
  CHECK(merged.has_value());
  auto doc = Document::parse_text(*merged, "merged", diag);
  auto k = doc->root().table("kernel");
  DOUBLES_EQUAL(100.0, k->number("rate_hz", 10, 1000), 0);
  LONGS_EQUAL(3, k->integer("max_catchup_ticks", 0, 100));
}

TEST(TomlReader, FileBundleServesRecordedFilesInReplay) {
  FileBundle live;
  auto text = live.get("config/keel.toml");
  CHECK(text.has_value());
  const std::string blob = live.serialize("[kernel]\n");
  FileBundle replay;
  std::string err;
  auto cfg = replay.parse(blob, err);
  CHECK_TEXT(cfg.has_value(), err.c_str());
  STRCMP_EQUAL("[kernel]\n", cfg->c_str());
  auto again = replay.get("config/keel.toml");
  CHECK(again.has_value());
  STRCMP_EQUAL(text->c_str(), again->c_str());
  CHECK_FALSE(replay.get("config/not-recorded.toml").has_value());  // replays never read disk
}

// Issue 15 item 15: "k.toml:0: k.toml:8: ..." said the place twice. A message that already
// names its file keeps its own location (each of its lines); any other gets file:line.
TEST(TomlReader, AMessageThatNamesItsPlaceIsNotPrefixedAgain) {
  Diagnostics d;
  d.error("k.toml", 0, "", "k.toml:8: station[0].key: bad\nk.toml:9: station[0].id: bad");
  d.error("k.toml", 0, "", "k.toml: permissions 0644 let group or others read the crew keys");
  d.error("k.toml", 3, "", "k.tomlish: not a location");
  d.error("k.toml", 0, "key", "k.toml:8: with a key it is a plain message");
  LONGS_EQUAL(5, d.lines().size());
  STRCMP_EQUAL("k.toml:8: station[0].key: bad", d.lines()[0].c_str());
  STRCMP_EQUAL("k.toml:9: station[0].id: bad", d.lines()[1].c_str());
  STRCMP_EQUAL("k.toml: permissions 0644 let group or others read the crew keys", d.lines()[2].c_str());
  STRCMP_EQUAL("k.toml:3: k.tomlish: not a location", d.lines()[3].c_str());
  STRCMP_EQUAL("k.toml:0: key: k.toml:8: with a key it is a plain message", d.lines()[4].c_str());
}

// Regression (tools/fuzz/key_file, issue 16): toml++'s error quotes the text it stopped at,
// newline included ("saw 'fals\n'"), so a syntax error came out as two lines, the second
// naming no file. Control characters of the file are escaped: one line, naming the file.
TEST(TomlReader, ASyntaxErrorQuotingTheFileStaysOneLineNamingTheFile) {
  for (const char* text : {"x = fals\n2e\n", "x = fals\r\n", "x = tru\x01\n", "format = \"a\"\nid = 0 x7c\n"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "q.toml", d) == nullptr, text);
    CHECK_TEXT(d.lines().size() == 1 && d.lines()[0].rfind("q.toml:", 0) == 0, d.text().c_str());
    CHECK_TEXT(d.text().find_first_of("\r\x01") == std::string::npos, d.text().c_str());
    CHECK_TEXT(d.lines()[0].find('\n') == std::string::npos, d.text().c_str());
    Diagnostics m;
    CHECK_TEXT(!merge_toml(text, "base", "", m).has_value(), text);
    CHECK_TEXT(m.lines().size() == 1 && m.lines()[0].find('\n') == std::string::npos, m.text().c_str());
  }
  Diagnostics d;
  (void)Document::parse_text("x = fals\n2e\n", "q.toml", d);
  CHECK_TEXT(d.lines()[0].find("saw 'fals\\n'") != std::string::npos, d.text().c_str());
}

// Regression (tools/fuzz/key_file, issue 16): a message quoting a value of the file
// (format = "a\nb" is not one of ...) came out over two lines; the second named no file.
TEST(TomlReader, AMessageQuotingAValueStaysOneLine) {
  auto doc = Document::parse_text("format = \"keel\\nx\\u0007\"\n", "v.toml", diag);
  CHECK_TEXT(doc != nullptr, diag.text().c_str());
  Table t = doc->root();
  (void)t.choice("format", {"keel-crew-keys-1"});
  LONGS_EQUAL(1, diag.lines().size());
  STRCMP_EQUAL("v.toml:1: format: \"keel\\nx\\x07\" is not one of: keel-crew-keys-1", diag.lines()[0].c_str());
  diag.warning("v.toml", 2, "k\ney", "a\rb");
  LONGS_EQUAL(1, diag.warnings().size());
  STRCMP_EQUAL("v.toml:2: k\\ney: warning: a\\rb", diag.warnings()[0].c_str());
}

// Regression (tools/fuzz/crew, issue 16): toml++ 3.3.0 ran into TOML_UNREACHABLE (undefined
// behaviour) on a backslash followed by some non-ASCII characters in a basic string (U+FEEF),
// directly or after a line-ending backslash's whitespace; both are refused naming the line.
TEST(TomlReader, AnEscapeBeforeANonAsciiCharacterIsASyntaxErrorNotUndefinedBehaviour) {
  for (const char* text : {"x = \"\"\"a\\\xef\xbb\xaf\"\"\"\n", "x = \"a\\\xef\xbb\xaf\"\n",
                           "y = 1\nx = \"\"\"a\\  \n  \xef\xbb\xaf\"\"\"\n", "x = [\"\"\"\"\n U4\nup=\r\nn\\\xef\xbb\xafm 0.\\n[\"!"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "e.toml", d) == nullptr, text);
    CHECK_TEXT(d.lines().size() == 1 && d.lines()[0].rfind("e.toml:", 0) == 0 &&
                   d.lines()[0].find("non-ASCII") != std::string::npos,
               d.text().c_str());
  }
  // Escaped backslashes and non-ASCII text that no backslash precedes still parse.
  Diagnostics d;
  auto doc = Document::parse_text("a = \"\\\\\xc3\xa9\"\nb = \"\"\"\\\\\n\xc3\xa9\"\"\"\nc = \"\"\"x\\\n  y \xc3\xa9\"\"\"\n", "ok.toml", d);
  CHECK_TEXT(doc != nullptr, d.text().c_str());
}

// Regression (tools/fuzz/mission, issue 16): a string right after '.' in a value
// ("x = 30.\"\"\"\"" then U+FEEF) went into toml++ 3.3.0's TOML_UNREACHABLE; refused naming
// the line. Dotted keys with a quoted part still parse.
TEST(TomlReader, AStringAfterADotInAValueIsASyntaxError) {
  for (const char* text : {"x = 30.\"\"\"\"\xef\xbb\xaf\"\"\n", "x = 1.\"a\"\n", "x = [1.'b']\n"}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "d.toml", d) == nullptr, text);
    CHECK_TEXT(d.lines().size() == 1 && d.lines()[0].rfind("d.toml:1: TOML syntax error: a string after '.'", 0) == 0,
               d.text().c_str());
  }
  Diagnostics d;
  auto doc = Document::parse_text("a.\"b\" = 1\n[t]\nc.'d' = { e.\"f\" = 2 }\n", "ok.toml", d);
  CHECK_TEXT(doc != nullptr, d.text().c_str());
}

// Regressions (make fuzz FUZZ_SECONDS=300, stop 22): a bare value followed by anything but a
// space, ',', ']', '}', '#' or the line's end made toml++ 3.3.0 read on, into
// TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace (key_file: NUL bytes, then U+FCFF;
// crew: '+' then '['), or into its date-time scan's assertion (mission: a space that does
// not separate a date and a time). Each is a syntax error on its line; real date-times with
// a space, and values before a comment, a comma or a bracket, still parse.
TEST(TomlReader, ABareValueEndsAtASeparatorOrOnlyADateTimeHasASpace) {
  const std::string nul_then_fcff("x =00\0\0={\"h\0\xef\xb3\xbf\0\0\x01\\\0", 20);
  for (const std::string& text : {nul_then_fcff, std::string("p=[+[[[[\"jbenc@@\"]]]]]\n"),
                                  std::string("h_min_= 10-------- 0#$A0-- pr"), std::string("x = 1 2\n"),
                                  std::string("x = 12-01-01 07:00:00\n"), std::string("x = true{a = 1}\n")}) {
    Diagnostics d;
    CHECK_TEXT(Document::parse_text(text, "v.toml", d) == nullptr, text.c_str());
    CHECK_TEXT(d.lines().size() == 1 && d.lines()[0].rfind("v.toml:1: TOML syntax error: after the value '", 0) == 0,
               d.text().c_str());
  }
  Diagnostics d;
  auto doc = Document::parse_text(
      "a = 1979-05-27 07:32:00Z\nb = 1979-05-27 07:32:00 # local\nc = [1979-05-27 07:32:00, 2, -3.5e+2]\n"
      "d = {e = 0x1F, f = inf} # x\ng = [true,false]\nh = 1_000 \n",
      "ok.toml", d);
  CHECK_TEXT(doc != nullptr, d.text().c_str());
}
