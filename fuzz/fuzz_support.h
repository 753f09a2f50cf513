// What the fuzz targets share: a scratch directory of their own, writing an input into a file there, and the
// smallest dataset the simulator makes (the valid rest around the one file a dataset target mutates).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "strata/sim/dataset.h"

namespace strata::fuzz {

// A new directory under $TMPDIR (or /dev/shm, a RAM disk, when it exists), kept for the process's life.
std::string scratchDirectory(const std::string& name);

// Replaces the file at path with the bytes (not atomically: the fuzzer's own scratch file).
void writeBytes(const std::string& path, const std::uint8_t* data, std::size_t size);

// A two-room building walked for a few keyframes, with scans of a few dozen points, a few features and detections,
// a person, and its ground truth; the same every time.
sim::Dataset tinyDataset();

}  // namespace strata::fuzz
