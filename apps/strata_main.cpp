// The `strata` command-line tool. `optimize` runs here; the subcommands that need the mapping stack run in a
// module loaded on demand (mapping_commands.h).
#include <CLI/CLI.hpp>

#include "exit_status.h"
#include "mapping_commands.h"
#include "optimize_command.h"
#include "strata/graph/linear_algebra_threads.h"

int main(int argc, char** argv) {
  namespace cli = strata::cli;
  // One BLAS/OpenMP thread under CHOLMOD: Ceres' own threads do the parallel work (linear_algebra_threads.h).
  strata::setLinearAlgebraThreads(1);
  CLI::App app{"Strata: hierarchical scene-graph SLAM"};
  app.require_subcommand(1);
  cli::OptimizeArguments optimize;
  cli::addOptimizeCommand(app, optimize);
  cli::SimulateArguments simulate;
  cli::addSimulateCommand(app, simulate);
  cli::RunArguments run;
  cli::addRunCommand(app, run);
  cli::VocabArguments vocab;
  cli::LoopsArguments loops;
  cli::addPlaceCommands(app, vocab, loops);
  cli::ViewArguments view;
  cli::addViewCommand(app, view);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, the shell convention.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  return cli::exitStatusOf([&] {
    if (app.got_subcommand("optimize")) return cli::runOptimize(optimize);
    cli::MappingCommand command;
    command.simulate = &simulate;
    command.run = &run;
    command.vocab = &vocab;
    command.loops = &loops;
    command.view = &view;
    if (app.got_subcommand("simulate")) command.kind = cli::MappingCommand::Kind::Simulate;
    else if (app.got_subcommand("run")) command.kind = cli::MappingCommand::Kind::Run;
    else if (app.got_subcommand("vocab")) command.kind = cli::MappingCommand::Kind::VocabTrain;
    else if (app.got_subcommand("loops")) command.kind = cli::MappingCommand::Kind::Loops;
    else if (app.got_subcommand("view")) command.kind = cli::MappingCommand::Kind::View;
    else return 0;
    return cli::runMappingCommand(command);
  });
}
