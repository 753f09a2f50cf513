// The subcommands that need the mapping stack (simulator, mapper, place recognition and, through them, PCL,
// OpenCV, GDAL, HDF5 ...) live in a module that `strata` loads only when one of them runs, so that
// `strata --help` and `strata optimize` start without loading some 170 shared libraries.
#pragma once

#include "place_commands.h"
#include "run_command.h"
#include "simulate_command.h"
#include "view_command.h"

namespace strata::cli {

struct MappingCommand {
  enum class Kind { Simulate, Run, VocabTrain, Loops, View };
  Kind kind = Kind::Run;
  const SimulateArguments* simulate = nullptr;
  const RunArguments* run = nullptr;
  const VocabArguments* vocab = nullptr;
  const LoopsArguments* loops = nullptr;
  const ViewArguments* view = nullptr;
};

// The module's entry point (extern "C", so that dlsym finds it by this name); returns the exit status.
constexpr const char* kMappingEntryPoint = "strata_run_mapping_command";
using MappingEntryPoint = int (*)(const MappingCommand&);

// In `strata`: loads the module (beside the executable, or in the installed library folder) and runs the
// command; throws IoError when the module cannot be loaded.
int runMappingCommand(const MappingCommand& command);

}  // namespace strata::cli
