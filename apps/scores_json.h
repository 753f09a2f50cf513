// The mapper's scores as the JSON summary `strata run --json` prints (one flat object; docs/mapper.md).
#pragma once

#include <nlohmann/json.hpp>

#include "strata/eval/mapper_scores.h"

namespace strata::cli {

nlohmann::json toJson(const eval::MapperScores& scores);

}  // namespace strata::cli
