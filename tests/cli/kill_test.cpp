// Nothing the user saved is lost: `strata optimize -o`, `strata vocab train -o` and `strata run -o`, killed with
// SIGKILL at several moments of their run, leave each output file either as it was before or complete as an
// unkilled run writes it, never torn.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "test_data.h"

namespace fs = std::filesystem;

namespace strata {
namespace {

using Files = std::map<std::string, std::string>;  // name in the output directory -> bytes

// Runs strata with `args`, killed with SIGKILL after `seconds` unless it ends first. Returns whether it was
// killed; when it was not, it must have succeeded.
bool runStrata(const std::vector<std::string>& args, double seconds) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    if (::chdir(fs::temp_directory_path().c_str()) != 0) ::_exit(126);  // where no folder is named like a scene
    std::vector<char*> argv{const_cast<char*>(STRATA_EXECUTABLE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(STRATA_EXECUTABLE, argv.data());
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return WIFSIGNALED(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "strata " << args.front() << " failed";
  return false;
}

double secondsToRun(const std::vector<std::string>& args) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(runStrata(args, 600));
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The files of a directory (the writers' temporary files, `NAME.tmp.*`, left out: what a reader opens is the name).
Files filesIn(const fs::path& dir) {
  Files files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.find(".tmp.") == std::string::npos) files[name] = slurp(e.path());
  }
  return files;
}

void restore(const fs::path& dir, const Files& files) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, bytes] : files) std::ofstream(dir / name, std::ios::binary) << bytes;
}

// Kills the command at moments through its unkilled run time (the writing comes at the end: more moments there),
// each time with `before` in its output directory, and checks that every file there is as before or as the
// unkilled run wrote it.
void expectNothingTorn(const std::vector<std::string>& args, const fs::path& dir, const Files& before) {
  const std::vector<double> moments = {0.2, 0.5, 0.8, 0.9, 0.95, 0.98, 1.0, 1.02};
  restore(dir, before);
  const double seconds = secondsToRun(args);
  const Files after = filesIn(dir);
  ASSERT_FALSE(after.empty());
  int kept = 0, written = 0, killed = 0;
  for (const double moment : moments) {
    restore(dir, before);
    killed += runStrata(args, seconds * moment);
    for (const auto& [name, bytes] : filesIn(dir)) {
      const auto old = before.find(name), fresh = after.find(name);
      const bool as_before = old != before.end() && old->second == bytes;
      const bool as_after = fresh != after.end() && fresh->second == bytes;
      EXPECT_TRUE(as_before || as_after) << name << " torn by a kill at " << moment << " of " << seconds
                                         << " s: " << bytes.size() << " bytes";
      kept += as_before && !as_after;
      written += as_after && !as_before;
    }
  }
  EXPECT_GT(kept, 0) << "no kill came before a file was replaced";
  std::printf("  %s (%.2f s): %d kills; %d files left as before, %d as written\n", args.front().c_str(), seconds,
              killed, kept, written);
}

fs::path workDirectory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("strata_kill_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(KilledWriters, OptimizeLeavesTheOldOrTheNewGraph) {
  const fs::path work = workDirectory("optimize");
  const std::string input = (work / "sphere.g2o").string();
  ASSERT_FALSE(runStrata({"optimize", "--synthetic", "--rings", "40", "--poses-per-ring", "40", "-o", input}, 600));
  const fs::path out = work / "out";
  expectNothingTorn({"optimize", input, "-o", (out / "optimized.g2o").string(), "--threads", "1"}, out,
                    {{"optimized.g2o", "an older graph"}});
}

TEST(KilledWriters, VocabTrainLeavesTheOldOrTheNewVocabulary) {
  STRATA_REQUIRE_DATA_FILE(images, "vision/images/opencv_samples");
  const fs::path out = workDirectory("vocab") / "out";
  expectNothingTorn({"vocab", "train", images, "-o", (out / "vocab.bin").string(), "--words", "300", "--iterations",
                     "3", "--seed", "4"},
                    out, {{"vocab.bin", "an older vocabulary"}});
}

TEST(KilledWriters, RunLeavesEachMapFileOldOrNew) {
  const fs::path out = workDirectory("run") / "map";
  // The previous map: another run's files in the directory.
  ASSERT_FALSE(runStrata({"run", "small", "--loops", "off", "--layers", "planes", "-o", out.string()}, 600));
  const Files before = filesIn(out);
  ASSERT_GE(before.size(), 5u);
  expectNothingTorn({"run", "small", "--loops", "off", "-o", out.string()}, out, before);
}

}  // namespace strata
