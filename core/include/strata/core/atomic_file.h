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

}  // namespace strata
