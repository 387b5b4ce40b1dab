#include "app/cli.hpp"

#include <cstring>
#include <iostream>

#include <CLI/CLI.hpp>

namespace keel::app {

std::string version_text(std::string_view tool) { return std::string(tool) + " " + kRevision; }

const char* exit_codes_text() noexcept {
  return "Exit codes: 0 ok, 1 a check of the tool's own failed, 2 usage, 3 bad configuration or input "
         "file, 4 runtime fault, 5 keel batch --check: an expectation failed.";
}

void cli_conventions(CLI::App& app, std::string_view tool) {
  app.set_version_flag("--version", version_text(tool), "Print the name and git revision, and exit");
  const std::string footer = app.get_footer();
  app.footer(footer.empty() ? exit_codes_text() : footer + "\n" + exit_codes_text());
}

int parse_cli(CLI::App& app, int argc, char** argv, std::string_view tool) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    for (char& c : what) {
      if (c == '\n') c = ' ';
    }
    std::cerr << tool << ": " << what << " (try --help)\n";
    return 2;
  }
  return -1;
}

int simple_help_version(int argc, char** argv, std::string_view tool, std::string_view usage) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--version") == 0) {
      std::cout << version_text(tool) << '\n';
      return 0;
    }
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::cout << usage << "\n\n" << exit_codes_text() << '\n';
      return 0;
    }
  }
  return -1;
}

}  // namespace keel::app
