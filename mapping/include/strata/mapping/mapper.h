// Mapper: builds the scene graph keyframe by keyframe — odometry; planes extracted from the lidar scan and
// associated to the map; the floors the robot drives on; rooms and corridors from facing walls (re-detected every
// room_interval keyframes, kept, revised or dropped as the walls settle) — with a local optimization after each
// keyframe and a global one on demand, which also places every keyframe in its room and finds the doors.
#pragma once

#include <map>
#include <memory>
#include <set>
#include <optional>
#include <vector>

#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/scene_graph.h"
#include "strata/mapping/loop_closer.h"
#include "strata/semantics/dirichlet_process_associator.h"
#include "strata/semantics/nearest_neighbour_associator.h"
#include "strata/semantics/plane_extractor.h"

namespace strata {

class ReprojectionFactor;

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

struct MapperOptions;
// Whether class_names[label] is one of dynamic_classes (a label without a name is not).
bool isDynamicClass(const MapperOptions& options, std::size_t label);

struct MapperOptions {
  MapperLayers layers = MapperLayers::Full;
  int local_window = 15;          // keyframes optimized after each new one
  int local_iterations = 4;
  int global_iterations = 50;
  // Association of an observed plane with a map plane predicted in the sensor frame: the same face (normals within
  // plane_angle_gate_deg), height ranges that meet, and the squared Mahalanobis distance of PosePlaneFactor's
  // residual below association_chi2 (3 dof, 99%), with the measurement's covariance plus what the prediction may be
  // off by (association_angle_sigma_deg on the normal, association_distance_sigma on the offset). The nearest wins.
  double plane_angle_gate_deg = 8;
  double association_angle_sigma_deg = 1.0;
  double association_distance_sigma = 0.05;  // [m]
  double association_chi2 = 11.34;
  double plane_extent_margin = 0.1;     // [m] the observed patch's heights must come this close to the plane's
  double min_plane_extent = 0.8;        // [m] smaller patches are not used
  double plane_loss_scale = 2.0;        // Huber scale of plane factors, in sigmas (0: plain least squares)
  double wall_min_top = 1.0;            // [m] above the sensor: furniture is lower than walls
  int min_wall_observations = 3;        // a plane seen from fewer keyframes is no wall (a stray fit)
  double furniture_depth = 1.5;         // [m]
  PlaneExtractorOptions extraction;
  // Floors: a keyframe whose height changed by less than level_step since the previous one is on a floor, the
  // one whose travel height is within floor_separation / 2 (a new floor otherwise); it keeps that height within
  // floor_sigma.
  double level_step = 0.08;       // [m]
  double floor_separation = 1.5;  // [m]
  double floor_sigma = 0.03;      // [m]
  double max_sensor_height = 2.0;  // [m] above the floor the robot stands on
  // Rooms (Full layers): detected every room_interval keyframes; each room's centre is tied to its walls by a
  // RoomPlanesFactor (centre within room_centre_sigma of midway, opposite walls parallel within
  // room_parallel_sigma, Huber beyond room_loss_scale sigmas) and to its floor's height by a FloorRoomFactor.
  int room_interval = 20;
  double room_centre_sigma = 0.1;     // [m]
  double room_parallel_sigma = 0.02;  // [rad, about 1.1 degrees]
  double room_loss_scale = 3.0;
  // Walls through floors: a settled wall (tie_min_observations) is tied by a CoplanarFactor to the wall of a lower
  // floor it continues (same facing within tie_angle_deg, offsets within tie_distance_gate, side by side along
  // at least tie_min_overlap), so that each floor's map stays in line with the floor below after the stairs.
  int tie_min_observations = 10;
  double tie_angle_deg = 3;
  double tie_distance_gate = 0.35;     // [m]
  double tie_min_overlap = 2.0;        // [m]
  double tie_normal_sigma = 0.01;      // [rad]
  double tie_distance_sigma = 0.05;    // [m]
  // Duplicates: two planes of one floor facing the same way within merge_angle_deg, merge_distance apart, whose
  // height ranges meet, are one plane (checked with the rooms and before the global optimization).
  double merge_angle_deg = 3;
  double merge_distance = 0.08;  // [m]
  // Doors: the robot went from one room to another with at most this many keyframes outside both (the doorway).
  int door_max_gap = 6;
  // Loop closure (any layers): with a vocabulary and camera features in the keyframes, each verified loop becomes
  // a BetweenFactorSE3 with the PnP information, Huber beyond loop_loss_scale sigmas.
  std::shared_ptr<const Vocabulary> vocabulary;
  LoopClosureOptions loops;
  double loop_loss_scale = 3.0;
  // Objects (any layers, with detections in the keyframes): each detection whose most likely class is not dynamic
  // goes to the associator; its object is a Point3 tied to the keyframe by a PoseObjectFactor (Huber beyond
  // object_loss_scale sigmas). Every object_refine_interval keyframes, and after the global optimization (over all
  // keyframes), the associator revises its assignments at the current poses and the factors follow. An object is
  // in the map (objects(), the scene graph) once min_object_detections detections support it.
  ObjectAssociation association = ObjectAssociation::DirichletProcess;
  DirichletProcessOptions dirichlet_process;
  NearestNeighbourOptions nearest_neighbour;
  std::vector<std::string> class_names;              // the detections' classes, in order (object node labels)
  std::vector<std::string> dynamic_classes = {"person"};  // things that move: not objects of the map
  int object_refine_interval = 10;
  int min_object_detections = 3;
  double object_loss_scale = 3.0;
  // Landmarks (with loop closure, whose feature tracks they use): a track seen from landmark_min_views keyframes
  // is triangulated with the current poses into a Point3 with a ReprojectionFactor per view (pixel sigma
  // landmark_pixel_sigma, Huber beyond landmark_loss_scale sigmas); later views add factors. With
  // semantic_weights on, the features' dynamic probabilities (CameraInput) go with the tracks: every view of a
  // landmark is weighted by semanticWeight of its track's (FeatureTracks::dynamicProbability, revised as views
  // come), and the loop closer weighs its bundle adjustment the same way and leaves out tracks likely on a
  // moving thing. Off, every view weighs 1.
  bool landmarks = true;
  bool semantic_weights = true;
  int landmark_min_views = 3;
  double landmark_pixel_sigma = 1.0;
  double landmark_loss_scale = 2.0;
  double landmark_max_reprojection = 8.0;  // [px] a view farther off at the current estimate is not added
};

// A floor the robot drove on: the height its sensor travels at there.
struct MapFloor {
  Key key = F(0);
  double travel_height = 0;
  // The floor's surface: the lowest upward-facing horizontal plane seen (twice at least) from this floor between
  // 0.2 m and max_sensor_height below the sensor, its height taken at the patch; NaN when none was seen.
  double elevation = 0;
  int keyframes = 0;
};

// What the keyframe's camera saw: features with descriptors, its intrinsics and where it sits on the body.
struct CameraInput {
  ImageFeatures features;
  PinholeCamera camera;
  SE3 T_body_camera;
  // Per feature, the probability that it lies on something dynamic (a person's box); empty: none is.
  std::vector<double> dynamic_probability;
};

// An object detection in the body frame: the box centre with its covariance, the box size, class probabilities.
struct ObjectMeasurement {
  Vector3 position = Vector3::Zero();
  Matrix3 covariance = Matrix3::Identity();
  Vector3 size = Vector3::Zero();
  std::vector<double> probabilities;
};

struct KeyframeInput {
  double time = 0;
  SE3 odometry;                               // T_{k-1}^-1 T_k as measured (ignored for the first keyframe)
  Matrix6 odometry_information = Matrix6::Identity();  // order [translation, rotation], for g2o's error
  std::vector<Eigen::Vector3f> scan;          // lidar frame
  SE3 T_body_lidar;
  std::optional<CameraInput> camera;  // for loop closure
  std::vector<ObjectMeasurement> objects;  // detections, for the object layer
};

// A plane of the map, in the world frame.
struct MapPlane {
  Key key = P(0);
  Plane3 plane{Vector3::UnitZ(), 0};
  Vector3 extent_min = Vector3::Zero(), extent_max = Vector3::Zero();  // of its observed patches, world frame
  int observations = 0;
  int floor = -1;  // the floor it was seen from (Full layers), -1 when floors are not tracked
  double sensor_height = 0;  // the sensor's height when the plane was first seen (world z)
  PlaneKind kind = PlaneKind::Other;  // see Mapper::planes()
};

// An object of the map, in the world frame.
struct MapObject {
  Key key = O(0);
  int label = 0;  // class index (MapperOptions::class_names)
  Vector3 position = Vector3::Zero();
  Vector3 size = Vector3::Zero();  // mean of its detections' box sizes, world axes
  std::vector<double> class_probabilities;
  int detections = 0;
  std::size_t first_keyframe = 0;  // that of its earliest detection
};

struct KeyframeReport {
  double milliseconds = 0;
  double loop_milliseconds = 0;  // of which loop detection and verification
  int planes_observed = 0, planes_new = 0, planes_associated = 0;
  bool loop_closed = false;
};

class Mapper {
 public:
  explicit Mapper(MapperOptions options = {}, SE3 first_pose = SE3());
  ~Mapper();

  KeyframeReport addKeyframe(const KeyframeInput& input);
  OptimizationSummary optimizeGlobal();

  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  std::size_t keyframes() const { return keyframes_; }
  SE3 pose(std::size_t keyframe) const { return graph_.pose3(X(keyframe)); }
  std::vector<SE3> poses() const;
  // The map planes with their kinds. Wall: vertical, seen from min_wall_observations keyframes, at least 1.2 m
  // wide, reaching from below the sensor to at least wall_min_top above it, and not standing within furniture_depth
  // in front of a larger parallel wall (a cabinet or a sofa against the wall). Horizontal: within 10 degrees of level and at least 2 m across (floors, ceilings).
  // Other: the rest (furniture, stair steps).
  std::vector<MapPlane> planes() const;
  std::vector<MapFloor> floors() const;
  const FactorGraph& graph() const { return scene_.graph(); }
  // The map: building, floors, rooms, planes and keyframes with their hierarchy (keyframes are placed in rooms,
  // and doors found, by optimizeGlobal()).
  const SceneGraph& scene() const { return scene_; }
  const MapperOptions& options() const { return options_; }
  // The verified loops, in the order they were closed.
  const std::vector<MapLoop>& loops() const { return loops_; }
  // The objects with at least min_object_detections detections, by key.
  std::vector<MapObject> objects() const;
  // Per detection given (in the order given, dynamic ones included), the index of its object's key O(i), whether
  // or not the object has enough detections to be in the map; -1 for a dynamic detection.
  std::vector<int> detectionObjects() const;

 private:
  void setPlaneNode(const MapPlane& plane);  // its extent into the scene graph
  void setPlaneKind(Key plane, PlaneKind kind);
  void addPlanes(const KeyframeInput& input, const std::vector<PlaneObservation>& observed, KeyframeReport* report);
  // The map plane of `floor` an observation (world extent lo..hi) belongs to, or -1.
  int associate(const PlaneObservation& obs, const SE3& T_lw, int floor, const Vector3& lo, const Vector3& hi) const;
  void addFloor();
  void closeLoops(const KeyframeInput& input, const std::vector<PlaneObservation>& observed, KeyframeReport* report);
  void optimizeLocal();
  // Rooms: detects them on the current planes and brings the room layer in line (mapper_rooms.cpp).
  void updateRooms();
  // A new room on its walls (a corridor's centre held at `along`, see RoomPlanesFactor).
  Key roomFor(const std::vector<std::pair<Key, Key>>& pairs, int floor, bool corridor, double along);
  void dropRoom(std::size_t index);
  void tieWallsAcrossFloors(const std::vector<MapPlane>& planes);
  // Duplicated map planes (one surface that association split while the map was off) become one (mapper_merge.cpp).
  void mergeDuplicatePlanes();
  void mergePlane(int from, int into);
  // Keyframes into the rooms that contain them, walls under their rooms, doors where the robot changed rooms.
  void placeInRooms();
  std::optional<Key> homeOf(int floor) const;  // the floor's node, or the building when floors are not tracked
  // Objects (mapper_objects.cpp): this keyframe's detections to the associator and the graph; the associator's
  // revisions into the graph; the confirmed objects into the scene graph, under their rooms.
  void addObjects(const KeyframeInput& input);
  void refineObjects(bool every_keyframe);
  void attachDetection(std::size_t detection);
  ObjectDetection worldDetection(std::size_t detection) const;
  void placeObjects();
  // Landmarks (mapper_landmarks.cpp): this keyframe's tracked features into landmarks and reprojection factors.
  void addLandmarks();

  struct MapRoom {
    Key key = R(0);
    int floor = -1;
    std::vector<Key> walls;  // sorted, for matching re-detections
    FactorId planes_factor{};
    std::optional<FactorId> floor_factor;
  };

  MapperOptions options_;
  SE3 first_pose_;
  SceneGraph scene_;
  FactorGraph& graph_ = scene_.graph();
  std::unique_ptr<Optimizer> optimizer_;
  std::size_t keyframes_ = 0;
  std::vector<MapPlane> planes_;  // extents and counts; the planes' values live in graph_
  std::vector<std::vector<int>> planes_seen_;  // per keyframe, map planes observed
  std::vector<MapFloor> floors_;
  std::vector<int> floor_of_;  // per keyframe, its floor (-1 on the stairs)
  std::vector<MapRoom> rooms_;
  std::vector<bool> tied_;    // per map plane: already tied to a wall of a lower floor
  std::vector<bool> merged_;  // per map plane: merged into another (its variable and node are gone)
  std::size_t next_room_ = 0;
  std::unique_ptr<LoopCloser> loop_closer_;  // made at the first keyframe with camera features
  std::vector<MapLoop> loops_;
  struct MapDetection {
    std::size_t keyframe = 0;
    ObjectMeasurement measurement;
    int object = -1;                  // the associator's id; -1 for a dynamic detection
    FactorId factor{};                // its PoseObjectFactor
  };
  std::unique_ptr<ObjectAssociator> associator_;  // made at the first detection
  std::vector<MapDetection> detections_;
  std::vector<std::size_t> associated_;  // detections_ indices in the associator's order
  std::vector<std::vector<std::size_t>> detections_in_;  // per keyframe
  std::set<int> object_variables_;  // associator ids with a variable in the graph
  struct MapLandmark {
    std::size_t last_seen = 0;  // the last keyframe observing it
    // One weight for all: semanticWeight of the track's dynamic probability.
    std::vector<std::pair<FactorId, std::shared_ptr<const ReprojectionFactor>>> views;
  };
  std::map<int, MapLandmark> landmarks_;          // per track with a landmark L(track)
  std::vector<std::vector<int>> landmarks_seen_;  // per keyframe, the landmarks (tracks) it observes
};

}  // namespace strata
