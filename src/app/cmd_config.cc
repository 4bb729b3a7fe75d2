// interceptor config check FILE | config show [FILE] [--seed N]
#include <iostream>

#include "app/commands.h"
#include "app/randomize.h"
#include "core/scenario.h"

namespace interceptor {

void RegisterConfigCommands(CLI::App& app) {
  CLI::App* config = app.add_subcommand("config", "Validate and show scenario files");
  config->require_subcommand(1);

  auto* check = config->add_subcommand("check", "Validate a scenario file; print its problems, one a line (exit 2)");
  auto check_file = std::make_shared<std::string>();
  check->add_option("file", *check_file, "scenario YAML file")->required();
  check->callback([check_file] {
    const Scenario s = LoadScenarioFromFile(*check_file);
    std::cout << *check_file << ": ok (" << s.name << ", " << s.uavs.size() << " UAVs, " << s.balloons.positions.size()
              << " balloons, " << s.duration << " s)\n";
  });

  auto* show = config->add_subcommand("show", "Print the resolved scenario (defaults filled in) as YAML");
  auto show_file = std::make_shared<std::string>();
  auto show_seed = std::make_shared<long long>(-1);
  show->add_option("file", *show_file, "scenario YAML file (default: the embedded challenge1)");
  show->add_option("--seed", *show_seed,
                   "the scenario `campaign --randomize` flies with this seed (its randomize block's draw)")
      ->check(CLI::Range(0LL, 1LL << 53));
  show->callback([show_file, show_seed] {
    const Scenario s = show_file->empty() ? LoadDefaultScenario() : LoadScenarioFromFile(*show_file);
    std::cout << ScenarioToYaml(*show_seed >= 0 ? RandomizeScenario(s, static_cast<std::uint64_t>(*show_seed)) : s);
  });
}

}  // namespace interceptor
