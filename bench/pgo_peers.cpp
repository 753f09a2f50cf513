// bench/pgo_peers: whole-process pose-graph optimization, `strata optimize IN -o OUT --objective chi2` against
// g2o's command-line program with Gauss-Newton and CHOLMOD (`g2o -i -1 -solver S -o OUT IN`, stopping on its
// gain), as each one's users run them, on the same machine in the same run.
//
// g2o is not part of Strata: build it outside the project and give its program with --g2o. Both tools read the
// same file; a dataset without VERTEX lines (CSAIL) is first written with odometry vertices, since g2o needs
// them. For each dataset the runs alternate (strata, then each g2o solver) so that drifts in the machine's speed
// fall on all alike; the time is the median wall-clock time of the process. g2o's best solver (the variable-block
// one and the fixed-block one that fits the dimension) is the one compared. The costs come from a separate,
// untimed pass: strata's --json and g2o's -v log (its last chi2); they are compared relative to g2o's. (On
// parking-garage g2o's log says 1.238684 and strata's 1.2386906; g2o's own solution, written at 17 digits by a g2o
// built to do so, has chi2 1.2386907 by strata's evaluation and by an independent script of g2o's error formula:
// the gap is in how g2o's log evaluates the chi2, not a lower minimum.)
// Prints a table with the ratios and writes a PNG strip plot of the per-repetition time ratios.
//
//   pgo_peers --g2o PATH [--strata PATH] [--data DIR] [--only NAME[,NAME]] [--repeat N] [--png FILE]
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "bench_data.h"
#include "plot.h"
#include "strata/core/errors.h"
#include "strata/graph/pose_graph_initialization.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/io/g2o.h"

extern char** environ;

namespace {

using namespace strata;
namespace fs = std::filesystem;

struct Arguments {
  std::string g2o;
  std::string strata = STRATA_CLI_PATH;
  std::string data = bench::dataDirectory();
  std::vector<std::string> only;
  int repeat = 3;
  std::string png = "pgo_peers.png";
};

struct Dataset {
  const char* name;
  const char* file;  // under the data folder
  int dimension;
};

const Dataset kDatasets[] = {{"sphere2500", "posegraph/SE-Sync/sphere2500.g2o", 3},
                             {"parking-garage", "posegraph/SE-Sync/parking-garage.g2o", 3},
                             {"intel", "posegraph/SE-Sync/intel.g2o", 2},
                             {"CSAIL", "posegraph/SE-Sync/CSAIL.g2o", 2},
                             {"M3500", "posegraph/nano-pgo/input_M3500_g2o.g2o", 2}};

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  bench::ArgumentReader in(argc, argv, "bench/pgo_peers.cpp");
  while (in.next()) {
    if (in.is("--g2o")) a.g2o = in.value();
    else if (in.is("--strata")) a.strata = in.value();
    else if (in.is("--data")) a.data = in.value();
    else if (in.is("--only")) a.only = bench::splitList(in.value());
    else if (in.is("--repeat")) a.repeat = std::max(1, in.integer());
    else if (in.is("--png")) a.png = in.value();
    else in.unknown();
  }
  return a;
}

// Runs argv with its standard output and error sent to the given files (or /dev/null); returns the exit status.
int runProcess(const std::vector<std::string>& args, const std::string& out = "/dev/null",
               const std::string& err = "/dev/null") {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw IoError(args[0] + ": cannot start: " + std::strerror(spawned));
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) throw IoError(args[0] + ": waitpid failed");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

double timedRun(const std::vector<std::string>& args) {
  const auto start = std::chrono::steady_clock::now();
  const int status = runProcess(args);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (status != 0) throw Error(args[0] + " exited with status " + std::to_string(status));
  return seconds;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The file both tools read: the dataset itself, or a copy with odometry vertices when it has none.
std::string inputFor(const std::string& path, const fs::path& scratch) {
  PoseGraphFile file = readPoseGraph(path);
  const bool has_vertices = std::visit([](const auto& g) { return !g.poses.empty(); }, file.graph);
  if (has_vertices) return path;
  const std::string out = (scratch / (fs::path(path).stem().string() + "_odometry.g2o")).string();
  std::visit(
      [&](auto& g) {
        g.poses = odometryInitialization(g, anchorPose(g), {});
        writeG2o(out, g);
      },
      file.graph);
  return out;
}

struct Tool {
  Tool(std::string n, std::vector<std::string> a) : name(std::move(n)), args(std::move(a)) {}
  std::string name;
  std::vector<std::string> args;  // the timed command
  std::vector<double> seconds;
  double chi2 = NAN;
  int iterations = 0;
};

void strataCost(Tool& t, const fs::path& scratch) {
  const std::string log = (scratch / "strata.json").string();
  std::vector<std::string> args = t.args;
  args.push_back("--json");
  if (runProcess(args, log) != 0) throw Error("strata optimize failed");
  const std::string text = readText(log);
  const auto j = nlohmann::json::parse(text.substr(text.rfind('{')));
  t.chi2 = j.at("chi2").get<double>();
  t.iterations = j.at("iterations").get<int>();
}

// g2o's -v log has one "iteration= k chi2= c ..." line per iteration.
void g2oCost(Tool& t, const fs::path& scratch) {
  const std::string log = (scratch / "g2o.log").string();
  std::vector<std::string> args = t.args;
  args.insert(args.begin() + 1, "-v");
  if (runProcess(args, "/dev/null", log) != 0) throw Error("g2o failed");
  std::istringstream in(readText(log));
  t.iterations = 0;
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("chi2= ");
    if (line.rfind("iteration=", 0) != 0 || at == std::string::npos) continue;
    t.chi2 = std::stod(line.substr(at + 6));
    ++t.iterations;
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool selected(const Arguments& a, const std::string& name) {
  return a.only.empty() || std::find(a.only.begin(), a.only.end(), name) != a.only.end();
}

}  // namespace

int main(int argc, char** argv) try {
  const Arguments a = parseArguments(argc, argv);
  if (a.g2o.empty() || !fs::exists(a.g2o)) {
    std::fprintf(stderr, "pgo_peers: give g2o's command-line program with --g2o PATH (built outside the project)\n");
    return 77;
  }
  const fs::path scratch = fs::temp_directory_path() / ("strata_pgo_peers_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  std::vector<bench::StripGroup> ratios;
  std::printf("%-15s %9s %9s %-18s %7s %16s %16s %9s %6s\n", "dataset", "strata_s", "g2o_s", "g2o solver", "ratio",
              "strata_chi2", "g2o_chi2", "rel_diff", "iters");
  for (const Dataset& d : kDatasets) {
    if (!selected(a, d.name)) continue;
    const std::string path = a.data + "/" + d.file;
    if (!fs::exists(path)) return bench::missingData("pgo_peers", path);
    const std::string input = inputFor(path, scratch);
    const std::string out = (scratch / "out.g2o").string();
    std::vector<Tool> tools;
    tools.emplace_back("strata",
                       std::vector<std::string>{a.strata, "optimize", input, "-o", out, "--objective", "chi2"});
    for (const char* solver : {"gn_var_cholmod", d.dimension == 2 ? "gn_fix3_2_cholmod" : "gn_fix6_3_cholmod"}) {
      tools.emplace_back(solver, std::vector<std::string>{a.g2o, "-i", "-1", "-solver", solver, "-o", out, input});
    }
    for (int r = 0; r < a.repeat; ++r) {
      for (Tool& t : tools) t.seconds.push_back(timedRun(t.args));
    }
    strataCost(tools[0], scratch);
    for (std::size_t k = 1; k < tools.size(); ++k) g2oCost(tools[k], scratch);
    const Tool& s = tools[0];
    const Tool& g = median(tools[1].seconds) <= median(tools[2].seconds) ? tools[1] : tools[2];
    const double ratio = median(s.seconds) / median(g.seconds);
    bench::StripGroup group{d.name, {}};
    for (int r = 0; r < a.repeat; ++r) group.values.push_back(s.seconds[r] / g.seconds[r]);
    ratios.push_back(group);
    std::printf("%-15s %9.4f %9.4f %-18s %7.3f %16.10g %16.10g %9.2e %3d/%-3d\n", d.name, median(s.seconds),
                median(g.seconds), g.name.c_str(), ratio, s.chi2, g.chi2, (s.chi2 - g.chi2) / g.chi2, s.iterations,
                g.iterations);
    std::fflush(stdout);
  }
  fs::remove_all(scratch);
  if (!ratios.empty() && !a.png.empty()) {
    bench::writeStripPlot(a.png, "strata / g2o, whole-process time (dots: repetitions, bar: mean)", ratios, 0.0, 2.0);
    std::printf("wrote %s\n", a.png.c_str());
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "pgo_peers: %s\n", e.what());
  return 1;
}
