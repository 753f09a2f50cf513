// The mapper's options: one struct per layer (planes, floors, rooms, objects, landmarks, loops) and the pipeline's
// own (which layers, the local window, iterations). validate() says what is wrong with a set of them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "strata/mapping/free_space.h"
#include "strata/mapping/loop_closer.h"
#include "strata/mapping/room_detector.h"
#include "strata/mapping/room_use.h"
#include "strata/place/triangulation.h"
#include "strata/place/vocabulary.h"
#include "strata/semantics/dirichlet_process_associator.h"
#include "strata/semantics/nearest_neighbour_associator.h"
#include "strata/semantics/plane_extractor.h"

namespace strata {

// Odometry: the odometry chain only. Planes: plus wall, floor and ceiling planes from the scans. Full: plus the
// floors the robot drives on and the rooms and corridors their walls bound.
enum class MapperLayers { Odometry, Planes, Full };
const char* toString(MapperLayers layers);
MapperLayers parseMapperLayers(const std::string& name);  // "odometry", "planes", "full"; throws InvalidArgument

// How detections become objects: none (no object layer), the Dirichlet-process associator, or the
// nearest-neighbour baseline.
enum class ObjectAssociation { None, DirichletProcess, NearestNeighbour };
const char* toString(ObjectAssociation association);
ObjectAssociation parseObjectAssociation(const std::string& name);  // "none", "dp", "nearest"; throws InvalidArgument

// Planes from the lidar scans, associated to the map, classified; duplicates merged and walls tied across floors.
struct PlaneLayerOptions {
  PlaneExtractorOptions extraction;
  double min_extent = 0.8;  // [m] patches smaller (second largest side) are not used
  // Association of an observed plane with a map plane predicted in the sensor frame: the same face (normals within
  // angle_gate_deg), height ranges that meet (to within extent_margin), and the squared Mahalanobis distance of
  // PosePlaneFactor's residual below association_chi2 (3 dof, 99%), with the measurement's covariance plus what
  // the prediction may be off by (association_angle_sigma_deg on the normal, association_distance_sigma on the
  // offset). The nearest wins. A wall's patch more than association_gap along the wall from the plane's extent,
  // where the robot's path crossed the plane's line in between (no wall runs on there: a corridor between two rooms'
  // walls), is another wall, however near its offset: such walls are often a few centimetres to a few tens out of
  // line, which a drifted pose cannot tell from in line, and one wrong association pulls all the keyframes behind it
  // onto the other wall (the duplicates' merge below keeps them apart too). Where the path did not cross (the wall
  // may run on behind what hid it), the gate alone decides, so that a drifted pose is pulled back onto the wall.
  double angle_gate_deg = 8;
  double association_angle_sigma_deg = 1.0;
  double association_distance_sigma = 0.05;  // [m]
  double association_chi2 = 11.34;
  double association_gap = 1.0;  // [m]
  double extent_margin = 0.1;    // [m]
  double loss_scale = 2.0;       // Huber scale of plane factors, in sigmas (0: plain least squares)
  // An observed patch is a wall candidate when its normal's component along the world's up is below
  // wall_max_up_component (on the stairs only those are used); its horizontal extent is taken from its points
  // within wall_band_height of the sensor's height, the longest run of them with no gap over the extraction's
  // cluster_tolerance + wall_run_gap_margin (a wall's patch can run on along the floor and meet another wall).
  double wall_max_up_component = 0.2;
  double wall_band_height = 0.9;     // [m]
  double wall_run_gap_margin = 0.2;  // [m]
  // Kinds. Wall: within level_tolerance_deg of vertical, seen from min_wall_observations keyframes, at least
  // wall_min_width wide, reaching from below the sensor to at least wall_min_top above it, and not furniture: a
  // parallel plane (within furniture_parallel_deg) furniture_min_offset to furniture_depth in front of a wider and
  // taller wall, side by side with it over more than furniture_min_overlap of its width (a cabinet, a sofa).
  // Horizontal: within level_tolerance_deg of level and at least horizontal_min_size across (floors, ceilings).
  // Other: the rest (furniture, stair steps).
  double level_tolerance_deg = 10;
  int min_wall_observations = 3;
  double wall_min_width = 1.2;  // [m]
  double wall_min_top = 1.0;    // [m] above the sensor: furniture is lower than walls
  double furniture_parallel_deg = 5;
  double furniture_min_offset = 0.05;  // [m]
  double furniture_depth = 1.5;        // [m]
  double furniture_min_overlap = 0.5;  // of the furniture plane's width
  double horizontal_min_size = 2.0;    // [m]
  // Walls through floors (Full layers): a settled wall (tie_min_observations) is tied by a CoplanarFactor (Huber
  // beyond tie_loss_scale sigmas) to the wall of a lower floor it continues (same facing within tie_angle_deg,
  // offsets within tie_distance_gate, side by side along at least tie_min_overlap), so that each floor's map stays
  // in line with the floor below after the stairs.
  int tie_min_observations = 10;
  double tie_angle_deg = 3;
  double tie_distance_gate = 0.35;   // [m]
  double tie_min_overlap = 2.0;      // [m]
  double tie_normal_sigma = 0.01;    // [rad]
  double tie_distance_sigma = 0.05;  // [m]
  double tie_loss_scale = 2.0;
  // Duplicates (Full layers): two planes of one floor facing the same way within merge_angle_deg, merge_distance
  // apart, whose height ranges meet, are one plane (checked with the rooms and before the global optimization),
  // unless the robot's path crossed their line between them more than association_gap from both (as above).
  double merge_angle_deg = 3;
  double merge_distance = 0.08;  // [m]
};

// Floors (Full layers): a keyframe whose height changed by less than level_step since the previous one is on a
// floor, the one whose travel height is within floor_separation / 2 (a new floor otherwise); it keeps that height
// within floor_sigma. A floor's surface (MapFloor::elevation) is the lowest plane of kind Horizontal facing up
// (normal z above surface_min_normal_z), seen surface_min_observations times from the floor, between
// surface_min_depth and max_sensor_height below the sensor.
struct FloorLayerOptions {
  double level_step = 0.08;        // [m]
  double floor_separation = 1.5;   // [m]
  double floor_sigma = 0.03;       // [m]
  double max_sensor_height = 2.0;  // [m] above the floor the robot stands on
  double surface_min_depth = 0.2;  // [m] below the sensor (tables and desks are higher up)
  double surface_min_normal_z = 0.9;
  int surface_min_observations = 2;
};

// Rooms (Full layers): detected every MapperOptions::revision_interval keyframes; each room's centre is tied to its
// walls by a RoomPlanesFactor (centre within centre_sigma of midway, opposite walls parallel within
// parallel_sigma, Huber beyond loss_scale sigmas; a corridor's centre held within corridor_along_sigma of where it
// was detected along it) and to its floor's height by a FloorRoomFactor (height_sigma).
struct RoomLayerOptions {
  RoomDetectorOptions detection;
  double centre_sigma = 0.1;     // [m]
  double parallel_sigma = 0.02;  // [rad, about 1.1 degrees]
  double loss_scale = 3.0;
  double corridor_along_sigma = 1.0;  // [m]
  double height_sigma = 0.03;         // [m]
  // Doors: the robot went from one room to another with at most door_max_gap keyframes outside both (the
  // doorway); a door within door_merge_distance of one already known between the same rooms is that one.
  int door_max_gap = 6;
  double door_merge_distance = 1.5;  // [m]
  // A room in which the robot climbed over stairwell_min_climb of a storey (in one stretch of keyframes on the
  // stairs, within a storey of the room's height; a storey: from the room's floor to the nearest other,
  // floors.floor_separation with one floor) is a stairwell.
  double stairwell_min_climb = 0.5;
  // Rooms of any shape from the free space the scans swept on each floor (free_space.h). A region that a wall-pair
  // room matches (footprint IoU >= region_match_iou) stays that room; a wall-pair room that spans two regions or
  // more (each covering contradiction_share of its own area inside it) is not a room; every other region becomes
  // a room with its outline, tied to the walls along its edges (within wall_snap_distance and wall_snap_deg,
  // facing into it) by a RoomWallsFactor of sigma centre_sigma; it needs two walls that are not parallel.
  bool free_space_rooms = true;
  FreeSpaceOptions free_space;
  double region_match_iou = 0.6;
  double contradiction_share = 0.5;
  double wall_snap_distance = 0.3;  // [m]
  double wall_snap_deg = 10;
  double max_corridor_width = 2.6;  // [m] a room of any shape no wider than this and long is a corridor
  RoomUseOptions use;
};

// Objects (any layers, with detections in the keyframes): each detection whose most likely class is not dynamic
// goes to the associator; its object is a Point3 tied to the keyframe by a PoseObjectFactor (Huber beyond
// loss_scale sigmas). Every refine_interval keyframes, and before the global optimization (over all keyframes),
// the associator revises its assignments at the current poses and the factors follow. An object is in the map
// (objects(), the scene graph) once min_detections detections support it.
struct ObjectLayerOptions {
  ObjectAssociation association = ObjectAssociation::DirichletProcess;
  DirichletProcessOptions dirichlet_process;
  NearestNeighbourOptions nearest_neighbour;
  std::vector<std::string> class_names;                   // the detections' classes, in order
  std::vector<std::string> dynamic_classes = {"person"};  // things that move: not objects of the map
  int refine_interval = 10;
  int min_detections = 3;
  double loss_scale = 3.0;
  // [m] an object whose centre is in no room but this close to one is in it: things against a wall have their
  // centres about on the wall's face, where a room's outline runs
  double room_tolerance = 0.3;
};

// Whether class_names[label] is one of dynamic_classes (a label without a name is not).
bool isDynamicClass(const ObjectLayerOptions& options, std::size_t label);

// Landmarks (with loop closure, whose feature tracks they use): a track seen from min_views keyframes is
// triangulated with the current poses into a Point3 with a ReprojectionFactor per view (pixel_sigma, Huber beyond
// loss_scale sigmas) for the views within max_reprojection of it; later views add factors. Every view of a
// landmark is weighted by semanticWeight of its track's dynamic probability (revised as views come; 1 with
// MapperOptions::semantic_weights off).
struct LandmarkLayerOptions {
  bool enabled = true;
  int min_views = 3;
  double pixel_sigma = 1.0;
  double loss_scale = 2.0;
  double max_reprojection = 8.0;  // [px] a view farther off at the current estimate is not added
  TriangulationOptions triangulation;
  // The global optimization summarizes the landmarks seen only within 2 summary_span keyframes from a multiple of
  // summary_span: one RelativePosesFactor per such stretch takes the place of their views (marginal_summary.h), and
  // they follow the stretch's first keyframe afterwards. 0: every landmark in the global problem. At most 8 (a
  // factor of the optimizer connects at most 16 variables). Only landmarks whose pointLinearityIndex is below
  // summary_max_linearity are summarized (Civera et al.'s 0.1: a point seen over a short baseline is not linear
  // enough over its depth's uncertainty for a Gauss-Newton summary); the others stay in the problem.
  int summary_span = 6;
  double summary_max_linearity = 0.1;
  // With semantic weights, the detector's people (detections of a dynamic class) as boxes in the world: a landmark
  // inside one seen within person_window keyframes of its views is on that person with the detection's probability
  // of a dynamic class (combined with its track's evidence). A box tells a point on a person from the wall behind
  // them, which the person's image box holds too, and keeps a person known for the keyframes their detection is
  // missed. At most local_window - 2: a landmark is reweighed only while its views are in the local window. A
  // sighting counts once one of another keyframe within person_window is within person_confirm_distance of it (a
  // person standing, or a step further): the detector's false people are single detections at random places.
  bool person_sightings = true;
  // A confirmed sighting is carried into the next keyframe, where the detector may miss the person (past its range,
  // half out of the image), while that keyframe's lidar shows returns in the upper half of its box, and for up to
  // person_window keyframes while the lidar shows neither them nor the place empty (carryStandingPeople): a person
  // standing for minutes stays a person between their detections, and their points with them.
  bool carry_standing_people = true;
  // The tracks the sightings place on people also go to the loop closer's verification (LoopCloser::notePeople),
  // so that no loop rests on a person standing where they stood at the other visit. Off by default: on
  // bench/dynamic's camera-led maps it took the one such loop out (busy seed 8) but cost a few true loops per run,
  // and the maps' errors were larger on average, the crowd's most (docs/objects.md).
  bool sightings_in_loop_closure = false;
  int person_window = 8;
  double person_confirm_distance = 1.5;  // [m]
  // A confirmed sighting's lidar returns (off the scan's planes) show where the person stood at that keyframe: a
  // feature of that keyframe whose ray passes within person_ray_tolerance_deg of one, horizontally, at a height
  // within the person's box, is on the person (who hides what is behind them), however far off its landmark was
  // triangulated, as a walking person's is. About half the lidar's horizontal step, so that a ray between two of
  // its columns on the person meets one, and one beside the person meets none further than that. 0: no ray test.
  double person_ray_tolerance_deg = 1.0;
  // A track is on a person by its rays once they met one in this many keyframes: a walker's feature is on the walker
  // in each view, a static point beside a person's silhouette seldom twice (crowd seed 1, ground-truth poses: of the
  // static points a ray test met, 99 of 400 were met twice; of the people's, 461 of 566).
  int person_ray_keyframes = 2;
};

// Loop closure (any layers): with a vocabulary and camera features in the keyframes, each verified loop becomes a
// BetweenFactorSE3 with the loop's information, Huber beyond loss_scale sigmas.
struct LoopLayerOptions {
  std::shared_ptr<const Vocabulary> vocabulary;  // none: no loop closure (and no landmarks)
  // closer.delay > 0 verifies on a worker thread: keyframe k's loop enters the map at keyframe k + delay (the last
  // ones at the global optimization), the same loops whatever the threads' timing; the validation below then runs
  // on a thread of its own too, its verdict taking effect `delay` keyframes after it starts. The default, 10, is
  // slack for the bursts of loops a revisit brings (the worker then takes longer per keyframe than the mapper);
  // 0 verifies inline, on the keyframe's own time.
  LoopClosureOptions closer = [] {
    LoopClosureOptions c;
    c.delay = 10;
    return c;
  }();
  double loss_scale = 3.0;
  // Each new loop is checked with the loops before it against the odometry chain: GNC (robust_pose_graph.h) on
  // the pose graph of the keyframes, their odometry and every verified loop. A loop that the rest contradicts is
  // switched off (its factor leaves the map; MapLoop::rejected), and one the rest later supports comes back.
  bool validate = true;
  // Test switch, off by default: after verified loops, wrong ones (a random keyframe at least 20 keyframes
  // older, a random relative pose, the verified loop's information; MapLoop::injected) are added so that they
  // are this share of all loops.
  double wrong_loop_share = 0;
  std::uint64_t wrong_loop_seed = 1;
};

struct MapperOptions {
  MapperLayers layers = MapperLayers::Full;
  int local_window = 15;  // keyframes optimized after each new one
  int local_iterations = 4;
  // A variable of the window (not a landmark) that is the only free one of at least this many factors (a wall seen
  // from keyframes that left the window) enters each local solve with those factors as one Gaussian at the solve's
  // start (LocalOptimizer::setHeldPriors): a place seen on every revisit then costs the local solve what a new one
  // costs. 0: every factor enters as it is.
  int local_held_priors = 4;
  int global_iterations = 50;
  // Every revision_interval keyframes (Planes and Full layers) the plane kinds are revised; with Full layers
  // duplicated planes are merged, rooms detected and walls tied across floors then too (0: only at the global
  // optimization).
  int revision_interval = 20;
  // The features' dynamic probabilities (CameraInput) go with the tracks: landmark views and the loop closer's
  // bundle adjustment are weighted by them, and tracks likely on a moving thing give no loop evidence.
  bool semantic_weights = true;
  PlaneLayerOptions planes;
  FloorLayerOptions floors;
  RoomLayerOptions rooms;
  ObjectLayerOptions objects;
  LandmarkLayerOptions landmarks;
  LoopLayerOptions loops;
};

// Throws InvalidArgument naming the first option out of its range ("MapperOptions: planes.loss_scale must be ...").
void validate(const MapperOptions& options);

}  // namespace strata
