#include "viewer_truth.h"

#include "strata/sim/world.h"

namespace strata::cli {

ViewerTruth viewerTruth(const sim::GroundTruth& truth) {
  ViewerTruth out;
  const std::vector<std::string>& classes = sim::classNames();
  for (const sim::GroundTruth::Room& r : truth.rooms) {
    double elevation = 0;
    for (const auto& f : truth.floors) {
      if (f.index == r.floor) elevation = f.elevation;
    }
    out.rooms.push_back({r.name, r.type, elevation, r.footprint});
  }
  for (const sim::GroundTruth::Object& o : truth.objects) {
    const bool known = o.label >= 0 && static_cast<std::size_t>(o.label) < classes.size();
    out.objects.push_back({known ? classes[o.label] : "class " + std::to_string(o.label), o.center, o.size, o.yaw});
  }
  for (const SE3& T : truth.poses) out.trajectory.push_back(T.translation());
  return out;
}

}  // namespace strata::cli
