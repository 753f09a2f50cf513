// `strata run`: the mapper over a dataset (a built-in scene, a scene file, or a dataset directory), with a readable
// summary, metrics against the ground truth when there is one, and the map written out.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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
  std::string loop_validation = "on";
  double wrong_loops = 0;  // test switch: share of wrong loops injected
  std::uint64_t wrong_loop_seed = 1;
  int loop_delay = -1;                     // keyframes; -1: the mapper's default (LoopLayerOptions::closer)
  std::vector<std::string> sensor_faults;  // test switch: KIND@FIRST[+COUNT] (eval/sensor_faults.h)
};

void addRunCommand(CLI::App& app, RunArguments& args);
int runMapper(const RunArguments& args);

}  // namespace strata::cli
