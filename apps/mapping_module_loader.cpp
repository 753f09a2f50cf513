// Loading the mapping module (mapping_commands.h) from where the build or the installation put it.
#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "mapping_commands.h"
#include "strata/core/errors.h"

namespace strata::cli {
namespace {

constexpr const char* kModuleName = "libstrata_mapping_commands.so";

std::filesystem::path executableDirectory() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path(".") : exe.parent_path();
}

}  // namespace

int runMappingCommand(const MappingCommand& command) {
  const std::filesystem::path dir = executableDirectory();
  // Beside the executable (the build tree), then the installed library folder relative to it.
  const std::vector<std::filesystem::path> candidates{dir / kModuleName,
                                                      dir / STRATA_MODULE_RELATIVE_DIR / kModuleName};
  std::string errors;
  for (const auto& path : candidates) {
    if (!std::filesystem::exists(path)) continue;
    void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      errors += std::string("; ") + ::dlerror();
      continue;
    }
    auto entry = reinterpret_cast<MappingEntryPoint>(::dlsym(module, kMappingEntryPoint));
    if (!entry) throw IoError(path.string() + " has no " + kMappingEntryPoint);
    return entry(command);  // the module stays loaded until the program exits
  }
  throw IoError(std::string("cannot load ") + kModuleName + " (looked beside " + dir.string() + " and in " +
                (dir / STRATA_MODULE_RELATIVE_DIR).string() + ")" + errors);
}

}  // namespace strata::cli
