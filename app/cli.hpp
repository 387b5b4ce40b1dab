// Command-line conventions every Keel executable follows (README.md "Command lines"):
//  - --help (every subcommand too) and --version: "TOOL REVISION" (the git revision the
//    binary was built from, embedded by mk/version.mk), both exit 0;
//  - a bad command line is one line on stderr, "TOOL: what is wrong (try --help)", exit 2;
//  - exit codes: 0 ok, 1 a tool's own "no" (a test that failed, a fuzz invariant broken),
//    2 usage, 3 a bad configuration or input file (file:line: key: what), 4 a runtime fault,
//    5 keel batch --check: an expectation failed (kernel/status.hpp ExitCode).
// Start-up code only (allocates, may throw inside CLI11, never in the run phase).
#pragma once

#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace keel::app {

extern const char* const kRevision;  // build/gen/app/version.cpp (mk/version.mk)

// "TOOL REVISION".
std::string version_text(std::string_view tool);
// The exit-code paragraph for --help footers.
const char* exit_codes_text() noexcept;
// Adds --version to `app` and the exit codes to its footer (keeping a footer it has).
void cli_conventions(CLI::App& app, std::string_view tool);
// Parses the command line. Returns -1 to go on; otherwise the process exit code: 0 after
// --help or --version (printed on stdout), 2 after one error line on stderr.
[[nodiscard]] int parse_cli(CLI::App& app, int argc, char** argv, std::string_view tool);
// For the executables without CLI11 (dis-fuzz, keel-bench): handles a lone --help or
// --version in argv. Returns -1 to go on, else 0 after printing `usage` or the version.
[[nodiscard]] int simple_help_version(int argc, char** argv, std::string_view tool, std::string_view usage);

}  // namespace keel::app
