// Typed, validated reading of Keel's TOML files (start-up only; allocates freely).
//
// Contract: every problem becomes one line "file:line: key: what is wrong, what is allowed"
// in a Diagnostics list; reading never throws and never stops at the first error, so a
// user sees every mistake in a file at once. Keys a caller never asked for are reported
// as unknown by Table::finish(). Dimensional values are written
//   key = { value = 14.2917, unit = "ft", source = "Appendix A: const double L = 14.2917" }
// and come back in SI (config/units.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "config/units.hpp"

namespace keel::config {

class Diagnostics {
 public:
  void error(std::string_view file, uint32_t line, std::string_view key, std::string_view what);
  // A warning: the file is usable, but something in it cannot mean what its author meant
  // (a coefficient that can never act). "file:line: key: warning: what". Not an error:
  // ok() stays true; check-config prints them.
  void warning(std::string_view file, uint32_t line, std::string_view key, std::string_view what);
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return warnings_; }
  // Another reader's errors and warnings, after these; one error line as it is.
  void append(const Diagnostics& other);
  void add_line(std::string line);
  [[nodiscard]] bool ok() const noexcept { return lines_.empty(); }
  [[nodiscard]] const std::vector<std::string>& lines() const noexcept { return lines_; }
  // All lines joined with '\n' (no trailing newline).
  [[nodiscard]] std::string text() const;

 private:
  std::vector<std::string> lines_;
  std::vector<std::string> warnings_;
};

class Document;

// A view of one TOML table. Cheap to copy; valid while its Document lives.
class Table {
 public:
  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] bool is_table(std::string_view key) const;
  [[nodiscard]] bool is_array(std::string_view key) const;
  [[nodiscard]] const std::string& file() const noexcept { return *file_; }
  [[nodiscard]] uint32_t line() const noexcept { return line_; }
  [[nodiscard]] uint32_t line_of(std::string_view key) const;
  [[nodiscard]] std::string path(std::string_view key) const;  // "initial.depth_m"

  // Plain values. `fallback` makes a key optional; without it the key is required.
  // Numbers must be finite and within [min, max].
  double number(std::string_view key, double min, double max,
                std::optional<double> fallback = std::nullopt);
  int64_t integer(std::string_view key, int64_t min, int64_t max,
                  std::optional<int64_t> fallback = std::nullopt);
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt);
  std::string string(std::string_view key, std::optional<std::string> fallback = std::nullopt);
  // A string that must be one of `allowed`; returns its index in `allowed`.
  size_t choice(std::string_view key, const std::vector<std::string_view>& allowed,
                std::optional<size_t> fallback = std::nullopt);
  std::vector<double> numbers(std::string_view key, size_t min_count, size_t max_count,
                              double min, double max);
  std::vector<std::string> strings(std::string_view key, bool required = true);

  // { value, unit, source } quantity, converted to SI and range-checked in SI.
  // With require_source the `source` string must be present and non-empty.
  double quantity(std::string_view key, Dimension dim, double min_si, double max_si,
                  bool require_source);
  // { value = [..], unit, source } array quantity.
  std::vector<double> quantities(std::string_view key, Dimension dim, size_t min_count,
                                 size_t max_count, double min_si, double max_si,
                                 bool require_source);
  // The `source` text of a quantity already read (empty when absent).
  [[nodiscard]] std::string source_of(std::string_view key) const;

  // Sub-tables and arrays of tables. A missing required table is an error.
  std::optional<Table> table(std::string_view key, bool required = true);
  std::vector<Table> tables(std::string_view key);  // [[key]] entries, may be empty

  // Report keys in this table that nobody read. Call once, after reading.
  void finish();
  // Mark a key as read without reading it (for keys handled elsewhere).
  void accept(std::string_view key);
  void error(std::string_view key, std::string_view what);

  Diagnostics& diagnostics() noexcept { return *diag_; }

 private:
  friend class Document;
  Table(const void* node, std::shared_ptr<const std::string> file, std::string prefix,
        uint32_t line, Diagnostics* diag);
  [[nodiscard]] const void* get(std::string_view key) const;
  const void* node_;  // toml::table
  std::shared_ptr<const std::string> file_;
  std::string prefix_;
  uint32_t line_;
  Diagnostics* diag_;
  std::shared_ptr<std::set<std::string>> read_;
};

// A parsed file. Holds the TOML tree; tables point into it.
class Document {
 public:
  // Parses `path`; a syntax error is reported with its line. nullptr when unreadable.
  static std::unique_ptr<Document> parse_file(const std::string& path, Diagnostics& diag);
  // Parses text held in memory; `name` stands in for the file name in messages.
  static std::unique_ptr<Document> parse_text(std::string text, const std::string& name,
                                              Diagnostics& diag);
  ~Document();
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;

  [[nodiscard]] Table root();
  // The exact text parsed (recorded into input logs so replays need no files).
  [[nodiscard]] const std::string& text() const noexcept { return text_; }

 private:
  Document() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string text_;
  std::shared_ptr<const std::string> file_;
  Diagnostics* diag_ = nullptr;
};

// Reads a whole file; nullopt when unreadable. Only regular files of at most
// io::kMaxTextFileBytes (io/regular_file.hpp): /dev/zero, a named pipe or a
// directory is refused, never read. The second form says why ("PATH: is a named pipe
// (FIFO), not a regular file").
std::optional<std::string> read_file(const std::string& path);
std::optional<std::string> read_file(const std::string& path, std::string& error);

}  // namespace keel::config

namespace keel::config {

// Merges `override_text` (TOML, e.g. "kernel.rate_hz = 100" lines from the command line)
// over `base_text` and returns the merged document as TOML text: the effective
// configuration that runs and is recorded in the input log. Errors go to `diag`.
std::optional<std::string> merge_toml(const std::string& base_text, const std::string& base_name,
                                      const std::string& override_text, Diagnostics& diag);

// The files a run reads (vehicle, scenario, crew), captured so a replay needs none of them.
class FileBundle {
 public:
  // Live: reads from disk and remembers the text. Replay: serves the remembered text.
  std::optional<std::string> get(const std::string& path);
  // Why the last get() found nothing ("is a named pipe (FIFO), not a regular file", ...).
  [[nodiscard]] const std::string& last_error() const noexcept { return last_error_; }
  void set_replay(bool replay) noexcept { replay_ = replay; }
  // Records a text obtained elsewhere (a compiled-in default) under `path`.
  void put(const std::string& path, const std::string& text);
  [[nodiscard]] std::string serialize(const std::string& config_text) const;
  // Parses serialize()'s output; returns the config text. nullopt when malformed.
  std::optional<std::string> parse(const std::string& blob, std::string& error);

 private:
  bool replay_ = false;
  std::vector<std::pair<std::string, std::string>> files_;
  std::string last_error_;
};

}  // namespace keel::config
