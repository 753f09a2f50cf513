// Descriptors as rows of a float matrix (SIFT: 128 columns), and the Texmex .fvecs/.ivecs files that the standard
// ANN benchmarks (ANN_SIFT10K, ANN_SIFT1M) come in.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace strata {

using Descriptors = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Each record: int32 dimension d, then d float32 (.fvecs) or int32 (.ivecs), little-endian. Throws IoError when
// the file cannot be opened and ParseError (file, record, problem) on a truncated record, a non-positive or
// changing dimension, or no records at all.
Descriptors readFvecs(const std::string& path);
std::vector<std::vector<int>> readIvecs(const std::string& path);

inline float squaredDistance(const float* a, const float* b, int dimension) {
  float s = 0;
  for (int i = 0; i < dimension; ++i) {
    const float d = a[i] - b[i];
    s += d * d;
  }
  return s;
}

}  // namespace strata
