// `strata simulate`: generate a synthetic dataset (and floor plans) from a built-in scene or a scene YAML file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace strata::cli {

struct SimulateArguments {
  std::string scene;
  std::string output;
  std::optional<std::uint64_t> seed;
  bool render = false;
  bool print_scene = false;
  bool json = false;
};

void addSimulateCommand(CLI::App& app, SimulateArguments& args);
int runSimulate(const SimulateArguments& args);

}  // namespace strata::cli
