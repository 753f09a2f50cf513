#include "strata/mapping/room_use.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace strata {
namespace {

constexpr std::size_t kRoomUsesWithObjects = 5;  // office .. storage: the uses objects tell apart

// How often an object of each class is found in a room of each use (office, meeting, lounge, bedroom, storage):
// prior knowledge of indoor furnishing, each column summing to about 1. Classes outside the table say nothing.
const std::map<std::string, std::array<double, kRoomUsesWithObjects>>& classLikelihoods() {
  static const std::map<std::string, std::array<double, kRoomUsesWithObjects>> table{
      {"chair", {0.25, 0.55, 0.08, 0.20, 0.04}},   {"table", {0.25, 0.20, 0.20, 0.04, 0.03}},
      {"sofa", {0.02, 0.02, 0.30, 0.03, 0.01}},    {"bed", {0.01, 0.01, 0.01, 0.40, 0.01}},
      {"monitor", {0.22, 0.04, 0.02, 0.02, 0.01}}, {"plant", {0.12, 0.12, 0.20, 0.04, 0.15}},
      {"cabinet", {0.13, 0.06, 0.19, 0.27, 0.75}},
  };
  return table;
}

}  // namespace

RoomUseProbabilities inferRoomUse(RoomKind kind, double area, const std::vector<std::string>& object_classes,
                                  const RoomUseOptions& options) {
  RoomUseProbabilities p{};
  if (kind == RoomKind::Corridor) {
    p[static_cast<std::size_t>(RoomUse::Corridor)] = 1;
    return p;
  }
  if (kind == RoomKind::Stairwell) {
    p[static_cast<std::size_t>(RoomUse::Stairwell)] = 1;
    return p;
  }
  std::array<double, kRoomUsesWithObjects> log_p{};
  log_p[static_cast<std::size_t>(RoomUse::Storage)] = std::log(area <= options.storage_max_area ? 3.0 : 0.3);
  for (const std::string& c : object_classes) {
    const auto row = classLikelihoods().find(c);
    for (std::size_t u = 0; u < kRoomUsesWithObjects; ++u) {
      log_p[u] += std::log(row == classLikelihoods().end() ? options.unknown_class_likelihood : row->second[u]);
    }
  }
  const double top = *std::max_element(log_p.begin(), log_p.end());
  double sum = 0;
  for (std::size_t u = 0; u < kRoomUsesWithObjects; ++u) sum += (p[u] = std::exp(log_p[u] - top));
  for (std::size_t u = 0; u < kRoomUsesWithObjects; ++u) p[u] /= sum;
  return p;
}

RoomUse likeliestUse(const RoomUseProbabilities& p) {
  return static_cast<RoomUse>(std::max_element(p.begin(), p.end()) - p.begin());
}

}  // namespace strata
