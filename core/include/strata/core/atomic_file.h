// Writing files so that a reader never sees a half-written one and a crash never destroys the old copy:
// write a temporary file beside the target, flush it to disk, then rename it over the target.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace strata {

// Calls write(stream) on a temporary file and renames it to path; throws IoError naming the path on failure
// (the temporary file is removed and any existing file at path is left untouched).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Creates a directory and any missing parents, as `mkdir -p` does (an output folder given as a/b/c just works);
// throws IoError naming the path when it cannot, or when it exists and is not a directory.
void makeDirectories(const std::string& path);

}  // namespace strata
