// A room's use from what is in it: naive Bayes over the classes of its objects, with a prior knowledge table of
// how often each class is found in each use (common indoor furnishing: a bed makes a bedroom, a table with many
// chairs a meeting room, a desk with a monitor an office, a sofa a lounge, cabinets alone storage) and a size
// prior (storage rooms are small). Corridors and stairwells are told by the room's kind.
#pragma once

#include <string>
#include <vector>

#include "strata/graph/scene_node.h"

namespace strata {

struct RoomUseOptions {
  double storage_max_area = 5.0;  // [m^2] rooms up to this size are more likely storage (prior x3), larger less (x0.3)
  double unknown_class_likelihood = 1.0;  // an object of a class the table does not know says nothing
};

// Probabilities over the uses (RoomUse order), summing to 1. A room or one of unknown kind with no objects gets
// the prior over the five room uses.
RoomUseProbabilities inferRoomUse(RoomKind kind, double area, const std::vector<std::string>& object_classes,
                                  const RoomUseOptions& options = {});

// The most probable use (Office for all-zero probabilities).
RoomUse likeliestUse(const RoomUseProbabilities& p);

}  // namespace strata
