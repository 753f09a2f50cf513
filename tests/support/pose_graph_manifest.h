// Reading ../shared/data/posegraph/MANIFEST.tsv: each dataset's file and its certified optimum ("f* (clean
// parse)", NaN when the column is empty). Shared by the data tests and bench/pgo.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "strata/core/errors.h"

namespace strata::testing {

struct ManifestEntry {
  std::string file;  // relative to the posegraph folder
  double fstar = NAN;
};

inline std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream s(line);
  for (std::string cell; std::getline(s, cell, '\t');) cells.push_back(cell);
  return cells;
}

// Throws IoError when the file cannot be opened and ParseError when a needed column is missing.
inline std::vector<ManifestEntry> readPoseGraphManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open (set STRATA_DATA_DIR to the shared data folder)");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = splitTabs(line);
  const auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw ParseError(path, 1, std::string("no column ") + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t file_col = column("file"), fstar_col = column("fstar_clean_parse");
  std::vector<ManifestEntry> out;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = splitTabs(line);
    if (cells.size() <= std::max(file_col, fstar_col)) continue;
    out.push_back({cells[file_col], cells[fstar_col].empty() ? NAN : std::stod(cells[fstar_col])});
  }
  return out;
}

}  // namespace strata::testing
