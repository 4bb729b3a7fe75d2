// interceptor: the command-line entry point. Exit 0 on success, 2 on bad input (the message
// names the file, line, column and key), 1 on an internal error.
#include <cstdio>
#include <exception>
#include <iostream>

#include "app/commands.h"
#include "app/invocation.h"
#include "core/error.h"
#include "core/log.h"

namespace interceptor {
extern const char kVersion[];  // "interceptor 0.1.0 (commit)": cmake/Version.cmake
}  // namespace interceptor

namespace {

// Bad input is one line: what is wrong, and the command whose --help tells more
// (tests/app/bad_input_test.sh walks every command with a table of bad inputs).
std::string OneLineFailure(const CLI::App* app, const CLI::Error& e) {
  std::string command = app->get_name();
  const CLI::App* deepest = app;
  for (const CLI::App* sub = app; sub;) {
    const std::vector<const CLI::App*> parsed = sub->get_subcommands([](const CLI::App* a) { return a->parsed(); });
    sub = parsed.empty() ? nullptr : parsed.front();
    if (sub) command += " " + sub->get_name(), deepest = sub;
  }
  std::string what = e.what();
  // A word where a subcommand must come: name it, and the ones there are.
  if (const std::vector<std::string> rest = deepest->remaining();
      !rest.empty() && rest.front().rfind('-', 0) != 0 && !deepest->get_subcommands({}).empty()) {
    what = "no command '" + rest.front() + "'; the commands are";
    for (const CLI::App* sub : deepest->get_subcommands({})) what += " " + sub->get_name();
  }
  while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
  for (char& c : what)
    if (c == '\n') c = ' ';
  return command + ": " + what + " (" + command + " --help lists the options)\n";
}

int Run(int argc, char** argv) {
  CLI::App app{"interceptor: find, track and intercept aerial targets with a team of UAVs (MBZIRC 2020 Challenge 1)",
               "interceptor"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(interceptor::kVersion));
  interceptor::SetInvocation(argc, argv, interceptor::kVersion);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.parse_complete_callback([&] { interceptor::InitLogging(log_level); });
  app.failure_message(OneLineFailure);
  interceptor::RegisterConfigCommands(app);
  interceptor::RegisterDesignCommands(app);
  interceptor::RegisterSimCommands(app);
  interceptor::RegisterRunCommands(app);
  interceptor::RegisterCampaignCommands(app);
  interceptor::RegisterPerceptionCommands(app);
  interceptor::RegisterDistributedCommands(app);
  interceptor::RegisterVehicleCommands(app);
  interceptor::RegisterExportCommands(app);
  interceptor::RegisterCameraCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return 0;
}

}  // namespace

// Every exception ends here: none escapes main.
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const interceptor::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const interceptor::IoError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "internal error: an unknown exception\n";
    return 1;
  }
}
