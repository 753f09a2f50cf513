// A simulated person's kind and schedule: the legs they walk or stand, back to back from t = 0, as the world holds
// them (building frame) and the ground truth records them (world frame).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/types.h"

namespace strata::sim {

enum class PersonKind : std::uint8_t { Walker, StopAndGo, Group, Sitter };

// "walker", "stop_and_go", "group", "sitter"; and back (nullopt for any other name).
const char* personKindName(PersonKind kind);
std::optional<PersonKind> personKindNamed(const std::string& name);

// A stretch of a schedule: walking from `from` to `to` (x-y) over [t0, t1], or standing where from == to.
struct PersonLeg {
  double t0 = 0, t1 = 0;  // [s]
  Vector2 from = Vector2::Zero(), to = Vector2::Zero();
  bool moving() const { return from != to; }
};

// The leg a schedule is in at time t: the last one starting at or before t (the first before it starts). `legs`
// not empty, in time order.
const PersonLeg& legAt(const std::vector<PersonLeg>& legs, double t);
// Whether the schedule walks at time t (standing before the first leg and after the last).
bool movingAt(const std::vector<PersonLeg>& legs, double t);

}  // namespace strata::sim
