#include "strata/sim/person_schedule.h"

#include <algorithm>

namespace strata::sim {

const char* personKindName(PersonKind kind) {
  switch (kind) {
    case PersonKind::Walker: return "walker";
    case PersonKind::StopAndGo: return "stop_and_go";
    case PersonKind::Group: return "group";
    case PersonKind::Sitter: return "sitter";
  }
  return "walker";
}

std::optional<PersonKind> personKindNamed(const std::string& name) {
  for (PersonKind k : {PersonKind::Walker, PersonKind::StopAndGo, PersonKind::Group, PersonKind::Sitter}) {
    if (name == personKindName(k)) return k;
  }
  return std::nullopt;
}

const PersonLeg& legAt(const std::vector<PersonLeg>& legs, double t) {
  const auto after = std::upper_bound(legs.begin(), legs.end(), t, [](double x, const PersonLeg& l) { return x < l.t0; });
  return after == legs.begin() ? legs.front() : *(after - 1);
}

bool movingAt(const std::vector<PersonLeg>& legs, double t) {
  const PersonLeg& l = legAt(legs, t);
  return l.moving() && t >= l.t0 && t <= l.t1;
}

}  // namespace strata::sim
