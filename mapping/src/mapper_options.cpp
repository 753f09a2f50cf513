#include "strata/mapping/mapper_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "strata/core/enum_names.h"
#include "strata/core/errors.h"

namespace strata {

namespace {

constexpr NameTable<MapperLayers, 3> kLayerNames{
    {{MapperLayers::Odometry, "odometry"}, {MapperLayers::Planes, "planes"}, {MapperLayers::Full, "full"}}};
constexpr NameTable<ObjectAssociation, 3> kAssociationNames{{{ObjectAssociation::DirichletProcess, "dp"},
                                                             {ObjectAssociation::NearestNeighbour, "nearest"},
                                                             {ObjectAssociation::None, "none"}}};

}  // namespace

const char* toString(MapperLayers layers) { return nameOf(kLayerNames, layers); }

MapperLayers parseMapperLayers(const std::string& name) {
  if (const auto layers = valueNamed(kLayerNames, name)) return *layers;
  throw InvalidArgument("unknown layers '" + name + "' (expected " + namesOf(kLayerNames) + ")");
}

const char* toString(ObjectAssociation association) { return nameOf(kAssociationNames, association); }

ObjectAssociation parseObjectAssociation(const std::string& name) {
  if (const auto association = valueNamed(kAssociationNames, name)) return *association;
  throw InvalidArgument("unknown association '" + name + "' (expected " + namesOf(kAssociationNames) + ")");
}

bool isDynamicClass(const ObjectLayerOptions& o, std::size_t label) {
  return label < o.class_names.size() &&
         std::find(o.dynamic_classes.begin(), o.dynamic_classes.end(), o.class_names[label]) != o.dynamic_classes.end();
}

namespace {

// Each check throws InvalidArgument naming the option, its value and what it must be (NaN fails every check).
class Check {
 public:
  explicit Check(const char* group) : group_(group) {}
  const Check& positive(const char* name, double v) const { return require(v > 0, name, v, "> 0"); }
  const Check& nonNegative(const char* name, double v) const { return require(v >= 0, name, v, ">= 0"); }
  const Check& atLeast(const char* name, double v, double lo) const {
    return require(v >= lo, name, v, ">= " + text(lo));
  }
  // lo < v <= hi
  const Check& within(const char* name, double v, double lo, double hi) const {
    return require(v > lo && v <= hi, name, v, "in (" + text(lo) + ", " + text(hi) + "]");
  }
  // lo <= v <= hi
  const Check& inClosed(const char* name, double v, double lo, double hi) const {
    return require(v >= lo && v <= hi, name, v, "in [" + text(lo) + ", " + text(hi) + "]");
  }

 private:
  static std::string text(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  }
  const Check& require(bool ok, const char* name, double v, const std::string& what) const {
    if (!ok)
      throw InvalidArgument(std::string("MapperOptions: ") + group_ + name + " must be " + what + " (got " + text(v) +
                            ")");
    return *this;
  }
  const char* group_;
};

void validatePlanes(const PlaneLayerOptions& o) {
  const PlaneExtractorOptions& e = o.extraction;
  Check("planes.extraction.")
      .nonNegative("voxel_size", e.voxel_size)
      .positive("distance_threshold", e.distance_threshold)
      .atLeast("min_inliers", e.min_inliers, 3)
      .nonNegative("max_planes", e.max_planes)
      .atLeast("ransac_iterations", e.ransac_iterations, 1)
      .positive("min_sigma", e.min_sigma)
      .atLeast("max_effective_points", e.max_effective_points, 1)
      .atLeast("max_sample", e.max_sample, 1)
      .nonNegative("min_patch_width", e.min_patch_width)
      .positive("cluster_tolerance", e.cluster_tolerance)
      .nonNegative("surface_radius", e.surface_radius)
      .within("surface_angle_deg", e.surface_angle_deg, 0, 90);
  Check("planes.")
      .nonNegative("min_extent", o.min_extent)
      .within("angle_gate_deg", o.angle_gate_deg, 0, 90)
      .positive("association_angle_sigma_deg", o.association_angle_sigma_deg)
      .positive("association_distance_sigma", o.association_distance_sigma)
      .positive("association_chi2", o.association_chi2)
      .nonNegative("association_gap", o.association_gap)
      .nonNegative("extent_margin", o.extent_margin)
      .nonNegative("loss_scale", o.loss_scale)
      .within("wall_max_up_component", o.wall_max_up_component, 0, 1)
      .positive("wall_band_height", o.wall_band_height)
      .nonNegative("wall_run_gap_margin", o.wall_run_gap_margin)
      .within("level_tolerance_deg", o.level_tolerance_deg, 0, 45)
      .atLeast("min_wall_observations", o.min_wall_observations, 1)
      .nonNegative("wall_min_width", o.wall_min_width)
      .nonNegative("wall_min_top", o.wall_min_top)
      .within("furniture_parallel_deg", o.furniture_parallel_deg, 0, 90)
      .nonNegative("furniture_min_offset", o.furniture_min_offset)
      .nonNegative("furniture_depth", o.furniture_depth)
      .within("furniture_min_overlap", o.furniture_min_overlap, 0, 1)
      .nonNegative("horizontal_min_size", o.horizontal_min_size)
      .atLeast("tie_min_observations", o.tie_min_observations, 1)
      .within("tie_angle_deg", o.tie_angle_deg, 0, 90)
      .positive("tie_distance_gate", o.tie_distance_gate)
      .nonNegative("tie_min_overlap", o.tie_min_overlap)
      .positive("tie_normal_sigma", o.tie_normal_sigma)
      .positive("tie_distance_sigma", o.tie_distance_sigma)
      .positive("tie_loss_scale", o.tie_loss_scale)
      .within("merge_angle_deg", o.merge_angle_deg, 0, 90)
      .nonNegative("merge_distance", o.merge_distance);
}

void validateFloors(const FloorLayerOptions& o) {
  Check("floors.")
      .positive("level_step", o.level_step)
      .positive("floor_separation", o.floor_separation)
      .positive("floor_sigma", o.floor_sigma)
      .positive("max_sensor_height", o.max_sensor_height)
      .nonNegative("surface_min_depth", o.surface_min_depth)
      .within("surface_min_normal_z", o.surface_min_normal_z, 0, 1)
      .atLeast("surface_min_observations", o.surface_min_observations, 1);
}

void validateRooms(const RoomLayerOptions& o) {
  const RoomDetectorOptions& d = o.detection;
  Check("rooms.detection.")
      .positive("min_width", d.min_width)
      .atLeast("max_width", d.max_width, d.min_width)
      .within("parallel_deg", d.parallel_deg, 0, 45)
      .nonNegative("overlap_margin", d.overlap_margin)
      .positive("corridor_ratio", d.corridor_ratio);
  Check("rooms.")
      .positive("centre_sigma", o.centre_sigma)
      .positive("parallel_sigma", o.parallel_sigma)
      .nonNegative("loss_scale", o.loss_scale)
      .positive("corridor_along_sigma", o.corridor_along_sigma)
      .positive("height_sigma", o.height_sigma)
      .nonNegative("door_max_gap", o.door_max_gap)
      .nonNegative("door_merge_distance", o.door_merge_distance)
      .positive("stairwell_min_climb", o.stairwell_min_climb)
      .within("region_match_iou", o.region_match_iou, 0, 1)
      .within("contradiction_share", o.contradiction_share, 0, 1)
      .positive("wall_snap_distance", o.wall_snap_distance)
      .within("wall_snap_deg", o.wall_snap_deg, 0, 45)
      .positive("max_corridor_width", o.max_corridor_width)
      .nonNegative("use.storage_max_area", o.use.storage_max_area)
      .positive("use.unknown_class_likelihood", o.use.unknown_class_likelihood);
  const FreeSpaceOptions& f = o.free_space;
  Check("rooms.free_space.")
      .atLeast("azimuth_bins", f.azimuth_bins, 8)
      .atLeast("band_high", f.band_high, f.band_low)
      .positive("drop_depth", f.drop_depth)
      .positive("max_range", f.max_range)
      .atLeast("cell", f.cell, 0.01)
      .nonNegative("wall_half_width", f.wall_half_width)
      .positive("door_width", f.door_width)
      .atLeast("max_door_width", f.max_door_width, f.door_width)
      .nonNegative("min_area", f.min_area)
      .nonNegative("max_clutter_area", f.max_clutter_area)
      .nonNegative("outline_tolerance", f.outline_tolerance)
      .atLeast("min_free_hits", f.min_free_hits, 1);
}

void validateObjects(const ObjectLayerOptions& o) {
  Check("objects.")
      .nonNegative("refine_interval", o.refine_interval)
      .atLeast("min_detections", o.min_detections, 1)
      .nonNegative("loss_scale", o.loss_scale)
      .nonNegative("room_tolerance", o.room_tolerance);
}

void validateLandmarks(const LandmarkLayerOptions& o) {
  Check("landmarks.")
      .atLeast("min_views", o.min_views, 2)
      .positive("pixel_sigma", o.pixel_sigma)
      .nonNegative("loss_scale", o.loss_scale)
      .positive("max_reprojection", o.max_reprojection)
      .inClosed("summary_span", o.summary_span, 0, 8)
      .positive("summary_max_linearity", o.summary_max_linearity)
      .positive("person_confirm_distance", o.person_confirm_distance)
      .inClosed("person_ray_tolerance_deg", o.person_ray_tolerance_deg, 0, 45)
      .atLeast("person_ray_keyframes", o.person_ray_keyframes, 1);
}

void validateLoops(const LoopLayerOptions& o) {
  Check("loops.").inClosed("wrong_loop_share", o.wrong_loop_share, 0, 0.9);
  const LoopClosureOptions& c = o.closer;
  Check("loops.closer.")
      .nonNegative("window", c.window)
      .nonNegative("delay", c.delay)
      .positive("projection_radius", c.projection_radius)
      .nonNegative("min_shared_landmarks", c.min_shared_landmarks)
      .atLeast("min_views", c.min_views, 1)
      .within("plane_angle_gate_deg", c.plane_angle_gate_deg, 0, 90)
      .positive("plane_distance_gate", c.plane_distance_gate)
      .nonNegative("plane_min_extent", c.plane_min_extent)
      .positive("max_translation_sigma", c.max_translation_sigma)
      .positive("max_rotation_sigma_deg", c.max_rotation_sigma_deg)
      .within("max_dynamic_probability", c.max_dynamic_probability, 0, 1)
      .positive("verification.pixel_sigma", c.verification.pixel_sigma);
  Check("loops.").nonNegative("loss_scale", o.loss_scale);
}

}  // namespace

void validate(const MapperOptions& o) {
  Check("")
      .atLeast("local_window", o.local_window, 1)
      .nonNegative("local_iterations", o.local_iterations)
      .nonNegative("local_held_priors", o.local_held_priors)
      .nonNegative("global_iterations", o.global_iterations)
      .nonNegative("revision_interval", o.revision_interval);
  validatePlanes(o.planes);
  validateFloors(o.floors);
  validateRooms(o.rooms);
  validateObjects(o.objects);
  validateLandmarks(o.landmarks);
  Check("landmarks.").inClosed("person_window", o.landmarks.person_window, 0, std::max(0, o.local_window - 2));
  validateLoops(o.loops);
}

}  // namespace strata
