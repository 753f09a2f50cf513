// The mapping module's entry point (mapping_commands.h).
#include "mapping_commands.h"

#include "exit_status.h"

extern "C" __attribute__((visibility("default"))) int strata_run_mapping_command(
    const strata::cli::MappingCommand& command) {
  using Kind = strata::cli::MappingCommand::Kind;
  return strata::cli::exitStatusOf([&] {
    switch (command.kind) {
      case Kind::Simulate: return strata::cli::runSimulate(*command.simulate);
      case Kind::Run: return strata::cli::runMapper(*command.run);
      case Kind::VocabTrain: return strata::cli::runVocabTrain(*command.vocab);
      case Kind::Loops: return strata::cli::runLoops(*command.loops);
      case Kind::View: return strata::cli::runView(*command.view);
    }
    return 3;
  });
}
