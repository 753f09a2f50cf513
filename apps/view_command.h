// `strata view`: the scene-graph viewer page (io/scene_graph_viewer.h) of a map directory (`strata run -o`) or a
// scene-graph JSON file, with the ground truth overlaid when it lies beside the map.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace strata::cli {

struct ViewArguments {
  std::string input;   // a map directory or a scene-graph JSON file
  std::string output;  // default: DIR/view.html, or the JSON file's name with .html
  std::string truth;   // a ground-truth folder or a dataset directory; default: DIR/groundtruth when present
  bool open = false;
};

void addViewCommand(CLI::App& app, ViewArguments& args);
int runView(const ViewArguments& args);

}  // namespace strata::cli
