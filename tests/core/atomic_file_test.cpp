#include "strata/core/atomic_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <unistd.h>

#include "strata/core/errors.h"

namespace strata {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temporaryPath(const char* name) {
  return ::testing::TempDir() + "/strata_" + std::to_string(::getpid()) + "_" + name;
}

TEST(MakeDirectories, CreatesMissingParentsAndAcceptsWhatExists) {
  const std::string root = ::testing::TempDir() + "strata_make_directories";
  std::filesystem::remove_all(root);
  const std::string deep = root + "/a/b/c";
  makeDirectories(deep);
  EXPECT_TRUE(std::filesystem::is_directory(deep));
  EXPECT_NO_THROW(makeDirectories(deep));  // again: nothing to do
  writeFileAtomically(root + "/file", [](std::ostream& out) { out << "x"; });
  EXPECT_THROW(makeDirectories(root + "/file"), IoError);  // a file stands there
  EXPECT_THROW(makeDirectories(root + "/file/below"), IoError);
  std::filesystem::remove_all(root);
}

}  // namespace

TEST(AtomicFile, ReplacesTheTargetWhole) {
  const std::string path = temporaryPath("replace.txt");
  writeFileAtomically(path, [](std::ostream& out) { out << "first"; });
  writeFileAtomically(path, [](std::ostream& out) { out << "second"; });
  EXPECT_EQ(slurp(path), "second");
  std::remove(path.c_str());
}

TEST(AtomicFile, KeepsTheOldFileWhenWritingFails) {
  const std::string path = temporaryPath("keep.txt");
  writeFileAtomically(path, [](std::ostream& out) { out << "precious"; });
  EXPECT_THROW(writeFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("crash while writing");
                                   }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "precious");
  EXPECT_FALSE(std::ifstream(path + ".tmp." + std::to_string(::getpid())).good());
  std::remove(path.c_str());
}

TEST(AtomicFile, UnwritableDirectoryIsAnIoError) {
  EXPECT_THROW(writeFileAtomically("/nonexistent/dir/out.g2o", [](std::ostream& out) { out << "x"; }), IoError);
}

}  // namespace strata
