// The `strata` command-line tool.
#include <iostream>

#include <CLI/CLI.hpp>

#include "optimize_command.h"
#include "place_commands.h"
#include "run_command.h"
#include "simulate_command.h"
#include "strata/core/errors.h"

int main(int argc, char** argv) {
  CLI::App app{"Strata: hierarchical scene-graph SLAM"};
  app.require_subcommand(1);
  strata::cli::OptimizeArguments optimize;
  strata::cli::addOptimizeCommand(app, optimize);
  strata::cli::SimulateArguments simulate;
  strata::cli::addSimulateCommand(app, simulate);
  strata::cli::RunArguments run;
  strata::cli::addRunCommand(app, run);
  strata::cli::VocabArguments vocab;
  strata::cli::LoopsArguments loops;
  strata::cli::addPlaceCommands(app, vocab, loops);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, the shell convention.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  try {
    if (app.got_subcommand("optimize")) return strata::cli::runOptimize(optimize);
    if (app.got_subcommand("simulate")) return strata::cli::runSimulate(simulate);
    if (app.got_subcommand("run")) return strata::cli::runMapper(run);
    if (app.got_subcommand("vocab")) return strata::cli::runVocabTrain(vocab);
    if (app.got_subcommand("loops")) return strata::cli::runLoops(loops);
  } catch (const strata::Error& e) {
    std::cerr << "strata: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "strata: internal error: " << e.what() << '\n';
    return 3;
  }
  return 0;
}
