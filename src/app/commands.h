// The `interceptor` command line: each file cmd_*.cc registers one command group on the app.
// Commands throw InputError for bad input; main() turns it into exit status 2.
#pragma once

#include <CLI/CLI.hpp>

namespace interceptor {

void RegisterConfigCommands(CLI::App& app);
void RegisterDesignCommands(CLI::App& app);
void RegisterSimCommands(CLI::App& app);
void RegisterRunCommands(CLI::App& app);
void RegisterCampaignCommands(CLI::App& app);
void RegisterPerceptionCommands(CLI::App& app);
void RegisterDistributedCommands(CLI::App& app);
void RegisterVehicleCommands(CLI::App& app);
void RegisterExportCommands(CLI::App& app);
void RegisterCameraCommands(CLI::App& app);

}  // namespace interceptor
