#include "view_command.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>

#include "file_paths.h"
#include "strata/core/errors.h"
#include "strata/io/scene_graph_json.h"
#include "strata/io/scene_graph_viewer.h"
#include "strata/sim/dataset.h"
#include "viewer_truth.h"

extern char** environ;

namespace strata::cli {
namespace {

std::string withoutExtension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/'), dot = path.find_last_of('.');
  return dot != std::string::npos && (slash == std::string::npos || dot > slash) ? path.substr(0, dot) : path;
}

// The page's title: the map folder's or file's name ("office" for build/out/office/).
std::string title(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The ground truth a map is shown with: the folder asked for (or a dataset's groundtruth/ inside it), else the map
// directory's own groundtruth/, else none.
std::optional<std::string> truthFolder(const ViewArguments& args, bool input_is_directory) {
  if (!args.truth.empty()) {
    if (isDirectory(args.truth + "/groundtruth")) return args.truth + "/groundtruth";
    if (isDirectory(args.truth)) return args.truth;
    throw IoError(args.truth + ": no such ground-truth folder or dataset directory");
  }
  if (input_is_directory && isDirectory(args.input + "/groundtruth")) return args.input + "/groundtruth";
  return std::nullopt;
}

// Opens the page in the desktop's browser (xdg-open); says so and carries on when there is none.
void openInBrowser(const std::string& path) {
  std::string program = "xdg-open", file = path;
  char* argv[] = {program.data(), file.data(), nullptr};
  pid_t pid = 0;
  int status = 0;
  if (::posix_spawnp(&pid, program.c_str(), nullptr, nullptr, argv, environ) != 0 || ::waitpid(pid, &status, 0) < 0 ||
      !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "strata view: could not open a browser (xdg-open); open %s by hand\n", path.c_str());
  }
}

}  // namespace

int runView(const ViewArguments& args) {
  const bool directory = isDirectory(args.input);
  const std::string map = directory ? args.input + "/scene_graph.json" : args.input;
  const std::string page = !args.output.empty() ? args.output
                           : directory          ? args.input + "/view.html"
                                                : withoutExtension(map) + ".html";
  const SceneGraph scene = loadSceneGraph(map);
  std::optional<ViewerTruth> truth;
  if (const std::optional<std::string> folder = truthFolder(args, directory)) {
    truth = viewerTruth(sim::readGroundTruth(*folder));
  }
  writeSceneGraphViewer(page, scene, title(args.input), truth ? &*truth : nullptr);
  std::printf("strata view: wrote %s (%zu nodes%s)\n", page.c_str(), scene.nodeCount(),
              truth ? ", ground truth overlaid" : "");
  if (args.open) openInBrowser(page);
  return 0;
}

}  // namespace strata::cli
