// `strata run`: the mapper over a dataset (a built-in scene, a scene file, or a dataset directory), with a readable
// summary, metrics against the ground truth when there is one, and the map written out.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace strata::cli {

struct RunArguments {
  std::string input;
  std::string output;
  std::string layers = "full";
  bool json = false;
  std::string loops = "on";
  std::string vocabulary;  // empty: trained on another simulated building
  std::string association = "dp";
  std::string semantic_weights = "on";
  std::string landmarks = "on";
};

void addRunCommand(CLI::App& app, RunArguments& args);
int runMapper(const RunArguments& args);

}  // namespace strata::cli
