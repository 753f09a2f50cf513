// Paths the subcommands are given: a dataset or map folder, or a file.
#pragma once

#include <sys/stat.h>

#include <string>

namespace strata::cli {

inline bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace strata::cli
