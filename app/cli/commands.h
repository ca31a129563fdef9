// The subcommands of `latentwalk`; each registers its flags and its run callback.
#pragma once
#include <CLI/CLI.hpp>

namespace lw::app {

void addGenerateCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);
void addTrainCommand(CLI::App& app);
void addEvaluateCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);
void addWalkCommand(CLI::App& app);
void addSimulateCommand(CLI::App& app);
void addPushCommand(CLI::App& app);  // push recovery in physics, and merge of its shards
void addReproduceCommand(CLI::App& app);  // every experiment over N training seeds
void addStudioCommand(CLI::App& app);  // studio window, or headless replay and demo

}  // namespace lw::app
