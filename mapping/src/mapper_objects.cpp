// The mapper's object layer: detections to the associator, objects as Point3 variables with PoseObjectFactors,
// the associator's revisions followed in the graph, and the confirmed objects placed in the scene graph.
#include <algorithm>
#include <set>

#include "strata/core/errors.h"
#include "strata/graph/pose_object_factor.h"
#include "strata/mapping/mapper.h"

namespace strata {

const char* toString(ObjectAssociation association) {
  switch (association) {
    case ObjectAssociation::None: return "none";
    case ObjectAssociation::DirichletProcess: return "dp";
    case ObjectAssociation::NearestNeighbour: break;
  }
  return "nearest";
}

ObjectAssociation parseObjectAssociation(const std::string& name) {
  if (name == "none") return ObjectAssociation::None;
  if (name == "dp") return ObjectAssociation::DirichletProcess;
  if (name == "nearest") return ObjectAssociation::NearestNeighbour;
  throw InvalidArgument("unknown association '" + name + "' (expected dp, nearest or none)");
}

bool isDynamicClass(const MapperOptions& o, std::size_t label) {
  return label < o.class_names.size() &&
         std::find(o.dynamic_classes.begin(), o.dynamic_classes.end(), o.class_names[label]) != o.dynamic_classes.end();
}

namespace {

ObjectDetection inWorld(std::size_t keyframe, const SE3& T_world_body, const ObjectMeasurement& m) {
  ObjectDetection d;
  d.keyframe = static_cast<int>(keyframe);
  d.position = T_world_body * m.position;
  const Matrix3 R = T_world_body.rotation().matrix();
  d.covariance = R * m.covariance * R.transpose();
  d.probabilities = m.probabilities;
  return d;
}

}  // namespace

ObjectDetection Mapper::worldDetection(std::size_t i) const {
  const MapDetection& d = detections_[i];
  return inWorld(d.keyframe, pose(d.keyframe), d.measurement);
}

void Mapper::addObjects(const KeyframeInput& input) {
  const std::size_t k = keyframes_ - 1;
  detections_in_.emplace_back();
  if (options_.association == ObjectAssociation::None) return;
  for (const ObjectMeasurement& m : input.objects) {
    if (m.probabilities.empty()) throw InvalidArgument("Mapper: an object detection without class probabilities");
    if (!associator_) {
      const int classes = static_cast<int>(m.probabilities.size());
      if (options_.association == ObjectAssociation::DirichletProcess) {
        associator_ = std::make_unique<DirichletProcessAssociator>(classes, options_.dirichlet_process);
      } else {
        associator_ = std::make_unique<NearestNeighbourAssociator>(classes, options_.nearest_neighbour);
      }
    }
    MapDetection d;
    d.keyframe = k;
    d.measurement = m;
    if (!isDynamicClass(options_, static_cast<std::size_t>(mostLikelyClass(m.probabilities)))) d.object = associator_->add(inWorld(k, pose(k), m));  // may throw
    detections_.push_back(d);
    detections_in_[k].push_back(detections_.size() - 1);
    if (d.object < 0) continue;
    associated_.push_back(detections_.size() - 1);
    attachDetection(detections_.size() - 1);
  }
  if (options_.object_refine_interval > 0 && (k + 1) % static_cast<std::size_t>(options_.object_refine_interval) == 0) {
    refineObjects(false);
  }
}

void Mapper::attachDetection(std::size_t i) {
  MapDetection& d = detections_[i];
  const Key key = O(static_cast<std::uint64_t>(d.object));
  if (!graph_.contains(key)) {
    graph_.addPoint3(key, worldDetection(i).position);
    object_variables_.insert(d.object);
  }
  auto factor = std::make_shared<PoseObjectFactor>(X(d.keyframe), key, d.measurement.position, d.measurement.covariance.inverse());
  if (options_.object_loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.object_loss_scale));
  d.factor = graph_.add(factor);
}

void Mapper::refineObjects(bool every_keyframe) {
  if (!associator_ || associated_.empty()) return;
  std::vector<ObjectDetection> all;
  for (std::size_t i : associated_) all.push_back(worldDetection(i));
  const std::vector<int> changed = associator_->refine(all, every_keyframe);
  std::set<int> touched;  // objects that lost or gained a detection
  for (int c : changed) {
    const std::size_t i = associated_[static_cast<std::size_t>(c)];
    graph_.remove(detections_[i].factor);
    touched.insert(detections_[i].object);
    detections_[i].object = associator_->objectOf(c);
    touched.insert(detections_[i].object);
    attachDetection(i);
  }
  // Objects left without detections go; those whose detections changed start from their detections' fused
  // position (a merge can move an object far from where its variable was); the others keep their estimates.
  std::set<int> live;
  for (const ObjectBelief& o : associator_->objects()) {
    live.insert(o.id);
    if (touched.count(o.id)) graph_.setPoint3(O(static_cast<std::uint64_t>(o.id)), o.position);
  }
  for (auto it = object_variables_.begin(); it != object_variables_.end();) {
    if (live.count(*it)) {
      ++it;
      continue;
    }
    const Key key = O(static_cast<std::uint64_t>(*it));
    if (scene_.hasNode(key)) scene_.removeNode(key);
    graph_.removeVariable(key);
    it = object_variables_.erase(it);
  }
}

std::vector<MapObject> Mapper::objects() const {
  std::vector<MapObject> out;
  if (!associator_) return out;
  for (const ObjectBelief& o : associator_->objects()) {
    if (static_cast<int>(o.detections.size()) < options_.min_object_detections) continue;
    MapObject m;
    m.key = O(static_cast<std::uint64_t>(o.id));
    m.label = o.label();
    m.position = graph_.point3(m.key);
    m.class_probabilities = o.class_probabilities;
    m.detections = static_cast<int>(o.detections.size());
    const int earliest = *std::min_element(o.detections.begin(), o.detections.end());
    m.first_keyframe = detections_[associated_[static_cast<std::size_t>(earliest)]].keyframe;
    for (int c : o.detections) {
      const MapDetection& d = detections_[associated_[static_cast<std::size_t>(c)]];
      m.size += pose(d.keyframe).rotation().matrix().cwiseAbs() * d.measurement.size;
    }
    m.size /= static_cast<double>(o.detections.size());
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<int> Mapper::detectionObjects() const {
  std::vector<int> out;
  for (const MapDetection& d : detections_) out.push_back(d.object);
  return out;
}

void Mapper::placeObjects() {
  for (Key key : scene_.nodes(Layer::Object)) scene_.removeNode(key);
  for (const MapObject& o : objects()) {
    // The room is looked up at the height of the sensor that saw the object: a room's height range is that of its
    // walls as the lidar saw them, which need not reach down to a chair's seat.
    const Vector3 at(o.position.x(), o.position.y(), pose(o.first_keyframe).translation().z());
    std::optional<Key> parent = scene_.roomAt(at);
    // Outside every room: under the floor the robot was on when it saw the object.
    if (!parent) parent = homeOf(floor_of_.empty() ? -1 : floor_of_[o.first_keyframe]);
    const auto label = static_cast<std::size_t>(o.label);
    const std::string class_name = label < options_.class_names.size() ? options_.class_names[label] : "class" + std::to_string(label);
    scene_.addNode(o.key, ObjectNode{class_name, AlignedBox3(o.position - 0.5 * o.size, o.position + 0.5 * o.size)}, parent);
  }
}

}  // namespace strata
