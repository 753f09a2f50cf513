// Small plots (PNG through cairo) for benchmarks: named series of (x, y) points, x on a log or a linear scale;
// strips of values per group.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace strata::bench {

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y); x > 0 on a log scale
};

// Throws IoError when the PNG cannot be written.
void writeLogXPlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<Series>& series, double y_min, double y_max);

// The same with x linear from 0, lines only: a long series such as a time per keyframe against its index.
void writeLinePlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<Series>& series, double y_min, double y_max);

// One column of values per group (each value a dot, jittered sideways; the mean a bar): a distribution at a glance.
// The title should say what a dot is.
struct StripGroup {
  std::string name;
  std::vector<double> values;
};
void writeStripPlot(const std::string& path, const std::string& title, const std::vector<StripGroup>& groups,
                    double y_min, double y_max);

}  // namespace strata::bench
