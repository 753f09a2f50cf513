#include "object_layer.h"

#include <algorithm>
#include <string>

#include <Eigen/Cholesky>

#include "strata/core/errors.h"
#include "strata/graph/pose_object_factor.h"
#include "strata/semantics/dirichlet_process_associator.h"
#include "strata/semantics/nearest_neighbour_associator.h"

namespace strata {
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

Key objectKey(int id) { return O(static_cast<std::uint64_t>(id)); }

}  // namespace

ObjectLayer::ObjectLayer(const ObjectLayerOptions& options, SceneGraph& scene, const FloorLayer& floors)
    : options_(options), scene_(scene), graph_(scene.graph()), floors_(floors) {}

ObjectLayer::~ObjectLayer() = default;

ObjectDetection ObjectLayer::worldDetection(std::size_t i) const {
  const MapDetection& d = detections_[i];
  return inWorld(d.keyframe, graph_.pose3(X(d.keyframe)), d.measurement);
}

void ObjectLayer::check(const std::vector<ObjectMeasurement>& detections) const {
  if (options_.association == ObjectAssociation::None || detections.empty()) return;
  const std::size_t classes = associator_ ? classes_ : detections.front().probabilities.size();
  for (const ObjectMeasurement& m : detections) {
    if (m.probabilities.empty()) throw InvalidArgument("Mapper: an object detection without class probabilities");
    if (m.probabilities.size() != classes) {
      throw InvalidArgument("Mapper: an object detection with " + std::to_string(m.probabilities.size()) +
                            " class probabilities, expected " + std::to_string(classes));
    }
    if (!m.position.allFinite() || Eigen::LLT<Matrix3>(m.covariance).info() != Eigen::Success) {
      throw InvalidArgument(
          "Mapper: an object detection whose position is not finite or covariance not positive definite");
    }
  }
}

void ObjectLayer::addKeyframe(std::size_t k, const std::vector<ObjectMeasurement>& detections) {
  detections_in_.emplace_back();
  if (options_.association == ObjectAssociation::None) return;
  for (const ObjectMeasurement& m : detections) {
    if (!associator_) {
      classes_ = m.probabilities.size();
      const int classes = static_cast<int>(classes_);
      if (options_.association == ObjectAssociation::DirichletProcess) {
        associator_ = std::make_unique<DirichletProcessAssociator>(classes, options_.dirichlet_process);
      } else {
        associator_ = std::make_unique<NearestNeighbourAssociator>(classes, options_.nearest_neighbour);
      }
    }
    MapDetection d;
    d.keyframe = k;
    d.measurement = m;
    const auto most_likely = static_cast<std::size_t>(mostLikelyClass(m.probabilities));
    if (!isDynamicClass(options_, most_likely)) d.object = associator_->add(inWorld(k, graph_.pose3(X(k)), m));
    detections_.push_back(d);
    detections_in_[k].push_back(detections_.size() - 1);
    if (d.object < 0) continue;
    associated_.push_back(detections_.size() - 1);
    attach(detections_.size() - 1);
  }
  if (options_.refine_interval > 0 && (k + 1) % static_cast<std::size_t>(options_.refine_interval) == 0) refine(false);
}

void ObjectLayer::attach(std::size_t i) {
  MapDetection& d = detections_[i];
  const Key key = objectKey(d.object);
  if (!graph_.contains(key)) {
    graph_.addPoint3(key, worldDetection(i).position);
    variables_.insert(d.object);
  }
  auto factor = std::make_shared<PoseObjectFactor>(X(d.keyframe), key, d.measurement.position,
                                                   d.measurement.covariance.inverse());
  if (options_.loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.loss_scale));
  d.factor = graph_.add(factor);
}

void ObjectLayer::refine(bool every_keyframe) {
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
    attach(i);
  }
  // Objects left without detections go; those whose detections changed start from their detections' fused
  // position (a merge can move an object far from where its variable was); the others keep their estimates.
  std::set<int> live;
  for (const ObjectBelief& o : associator_->objects()) {
    live.insert(o.id);
    if (touched.count(o.id)) graph_.setPoint3(objectKey(o.id), o.position);
  }
  for (auto it = variables_.begin(); it != variables_.end();) {
    if (live.count(*it)) {
      ++it;
      continue;
    }
    const Key key = objectKey(*it);
    if (scene_.hasNode(key)) scene_.removeNode(key);
    graph_.removeVariable(key);
    it = variables_.erase(it);
  }
}

void ObjectLayer::setActive(std::size_t first, std::size_t last) {
  std::set<int> seen;
  for (std::size_t i = first; i <= last; ++i) {
    for (std::size_t d : detections_in_[i]) seen.insert(detections_[d].object);
  }
  for (int id : variables_) graph_.setConstant(objectKey(id), !seen.count(id));
}

void ObjectLayer::releaseAll() {
  for (int id : variables_) graph_.setConstant(objectKey(id), false);
}

std::vector<MapObject> ObjectLayer::objects() const {
  std::vector<MapObject> out;
  if (!associator_) return out;
  for (const ObjectBelief& o : associator_->objects()) {
    if (static_cast<int>(o.detections.size()) < options_.min_detections) continue;
    MapObject m;
    m.key = objectKey(o.id);
    m.label = o.label();
    m.position = graph_.point3(m.key);
    m.class_probabilities = o.class_probabilities;
    m.detections = static_cast<int>(o.detections.size());
    const int earliest = *std::min_element(o.detections.begin(), o.detections.end());
    m.first_keyframe = detections_[associated_[static_cast<std::size_t>(earliest)]].keyframe;
    for (int c : o.detections) {
      const MapDetection& d = detections_[associated_[static_cast<std::size_t>(c)]];
      m.size += graph_.pose3(X(d.keyframe)).rotation().matrix().cwiseAbs() * d.measurement.size;
    }
    m.size /= static_cast<double>(o.detections.size());
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<int> ObjectLayer::detectionObjects() const {
  std::vector<int> out;
  for (const MapDetection& d : detections_) out.push_back(d.object);
  return out;
}

void ObjectLayer::place() {
  for (Key key : scene_.nodes(Layer::Object)) scene_.removeNode(key);
  for (const MapObject& o : objects()) {
    // The room is looked up at the height of the sensor that saw the object: a room's height range is that of its
    // walls as the lidar saw them, which need not reach down to a chair's seat.
    const Vector3 at(o.position.x(), o.position.y(), graph_.pose3(X(o.first_keyframe)).translation().z());
    // Outside every room: under the floor the robot was on when it saw the object.
    const Key parent =
        scene_.roomAt(at, options_.room_tolerance).value_or(floors_.home(floors_.floorOf(o.first_keyframe)));
    const auto label = static_cast<std::size_t>(o.label);
    const std::string class_name =
        label < options_.class_names.size() ? options_.class_names[label] : "class" + std::to_string(label);
    scene_.addNode(o.key, ObjectNode{class_name, AlignedBox3(o.position - 0.5 * o.size, o.position + 0.5 * o.size)},
                   parent);
  }
}

}  // namespace strata
