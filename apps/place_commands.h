// `strata vocab train` (a vocabulary from images) and `strata loops` (loop closures over a folder of images).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace strata::cli {

struct VocabArguments {
  std::vector<std::string> inputs;  // images or folders of images
  std::string output;
  int words = 10000;
  int iterations = 5;
  std::string descriptor = "sift";
  int max_features = 1500;
  std::uint64_t seed = 1;
};

struct LoopsArguments {
  std::string images;
  std::string vocabulary;
  bool json = false;
  int exclude_recent = 1;
  int consistency = 1;
  int min_inliers = 25;
};

void addPlaceCommands(CLI::App& app, VocabArguments& vocab, LoopsArguments& loops);
int runVocabTrain(const VocabArguments& args);
int runLoops(const LoopsArguments& args);

}  // namespace strata::cli
