// What `strata run` computes, without printing it: the mapper's run over a dataset, its scores and the JSON summary
// that `--json` prints, the map written to the output directory when one is given. Shared by the CLI and the
// Python module, so that both give the same figures.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "run_command.h"
#include "strata/eval/mapper_run.h"
#include "strata/eval/mapper_scores.h"
#include "strata/sim/dataset.h"

namespace strata::cli {

struct MappedDataset {
  eval::MapperRun run;
  eval::MapperScores scores;
  std::string summary_json;  // one JSON object
};

// Throws as `strata run` reports: InvalidArgument, IoError, ParseError.
MappedDataset mapDataset(const RunArguments& args, const std::function<void(std::size_t, std::size_t)>& progress = {});
// The same on a dataset already loaded (args.input only names it in the summary).
MappedDataset mapDataset(const sim::Dataset& dataset, const RunArguments& args, double load_seconds,
                         const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace strata::cli
