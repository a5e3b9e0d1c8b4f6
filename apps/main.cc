// The `dvr` command line. Verbs live in apps/cmd_*.cc; this file only dispatches and turns
// errors into one line on stderr with exit code 2 (bad input or usage) or 1 (anything else).
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "apps/command.h"
#include "core/allocator.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"

namespace dvr::apps {
std::vector<CommandAdder>& command_adders() {
  static std::vector<CommandAdder> adders;
  return adders;
}

CLI::Validator fraction_check() {
  return CLI::Validator(
      [](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (!text.empty() && end == text.c_str() + text.size() && v >= 0.0 && v <= 1.0) return std::string();
        return "expected a fraction in [0, 1], got '" + text + "'";
      },
      "FRACTION");
}
}  // namespace dvr::apps

int main(int argc, char** argv) {
  using namespace dvr;
  core::keep_freed_memory();  // path NLPs reuse large blocks every iteration (core/allocator.h)
  CLI::App app{"dvr: task and motion planning with learned feasibility (logic-geometric programming)"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off");
  apps::CommandContext context;
  for (auto adder : apps::command_adders()) adder(app, context);
  app.parse_complete_callback([&] { core::set_log_level(log_level); });
  core::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "dvr: error: " << e.what() << " (see dvr --help)\n";
    return 2;
  } catch (const core::InputError& e) {
    std::cerr << "dvr: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dvr: error: " << e.what() << '\n';
    return 1;
  }
  return context.exit_code;
}
