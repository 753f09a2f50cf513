// Merging duplicated map planes. Association compares an observation with the map as it is; while the map is off
// (before a room or a tie pulls it in), one wall can start a second plane. Once optimization brings the two onto
// one surface, the younger is folded into the older: its observations move over, and whatever was built on it
// (rooms, ties across floors) goes, to be found again on the plane that remains.
#include <algorithm>
#include <cmath>
#include <set>

#include "strata/graph/coplanar_factor.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/mapping/mapper.h"

namespace strata {

void Mapper::mergeDuplicatePlanes() {
  const double cos_gate = std::cos(options_.merge_angle_deg * M_PI / 180);
  for (std::size_t a = 0; a < planes_.size(); ++a) {
    if (merged_[a]) continue;
    const Plane3 pa = graph_.plane3(planes_[a].key);
    for (std::size_t b = a + 1; b < planes_.size(); ++b) {
      if (merged_[b] || planes_[b].floor != planes_[a].floor) continue;
      const Plane3 pb = graph_.plane3(planes_[b].key);
      if (pa.normal().dot(pb.normal()) < cos_gate || std::abs(pa.distance() - pb.distance()) > options_.merge_distance) continue;
      const double margin = options_.plane_extent_margin;
      if (planes_[b].extent_min.z() > planes_[a].extent_max.z() + margin ||
          planes_[b].extent_max.z() < planes_[a].extent_min.z() - margin) {
        continue;
      }
      mergePlane(static_cast<int>(b), static_cast<int>(a));
    }
  }
}

void Mapper::mergePlane(int from, int into) {
  const Key gone = planes_[from].key, kept = planes_[into].key;
  // Rooms on the plane that goes are dropped (re-detected on the one that stays).
  for (std::size_t r = rooms_.size(); r-- > 0;) {
    if (std::binary_search(rooms_[r].walls.begin(), rooms_[r].walls.end(), gone)) dropRoom(r);
  }
  for (FactorId id : std::vector<FactorId>(graph_.factorsOf(gone))) {
    const std::shared_ptr<const Factor> f = graph_.factors().at(id);
    graph_.remove(id);
    if (dynamic_cast<const CoplanarFactor*>(f.get())) {
      // A tie across floors (lower plane first): the upper plane, if it stays, may be tied anew.
      const Key upper = f->keys()[1];
      if (upper != gone && upper.index() < tied_.size()) tied_[upper.index()] = false;
      continue;
    }
    const auto* observation = dynamic_cast<const PosePlaneFactor*>(f.get());
    if (!observation) continue;
    const Key pose = observation->keys()[0];
    auto& seen = planes_seen_[pose.index()];
    if (std::find(seen.begin(), seen.end(), into) != seen.end()) continue;  // that keyframe saw both: one factor
    auto moved = std::make_shared<PosePlaneFactor>(pose, kept, observation->measured(), observation->information());
    moved->setLoss(observation->loss());
    graph_.add(moved);
    seen.push_back(into);
  }
  for (auto& seen : planes_seen_) seen.erase(std::remove(seen.begin(), seen.end(), from), seen.end());
  for (Key child : scene_.children(gone)) scene_.setParent(child, scene_.parent(kept));
  scene_.removeNode(gone);
  graph_.removeVariable(gone);
  MapPlane& k = planes_[into];
  k.extent_min = k.extent_min.cwiseMin(planes_[from].extent_min);
  k.extent_max = k.extent_max.cwiseMax(planes_[from].extent_max);
  k.observations += planes_[from].observations;
  setPlaneNode(k);
  merged_[from] = true;
}

}  // namespace strata
