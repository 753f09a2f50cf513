#include "strata/sim/simulator.h"

#include <atomic>

#include "strata/core/angles.h"
#include "strata/core/pose2.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <thread>

#include "raycaster.h"

namespace strata::sim {
namespace {

using detail::Hit;
using detail::Raycaster;

// A stream of random numbers for (seed, keyframe, purpose), independent of thread scheduling.
Rng streamFor(std::uint64_t seed, std::uint64_t keyframe, std::uint64_t purpose) {
  std::uint64_t h = seed * 0x9E3779B97F4A7C15ULL + keyframe * 0xBF58476D1CE4E5B9ULL + purpose * 0x94D049BB133111EBULL;
  h ^= h >> 31;
  return Rng(h);
}

SE3 bodyToCamera() {
  Matrix3 R;  // columns: camera x (right) = -y_body, camera y (down) = -z_body, camera z (forward) = x_body
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return SE3(SO3::fromMatrix(R), Vector3::Zero());
}

struct Landmark {
  Vector3 position;  // building frame; for people, relative to the box centre
  Vector3 normal;
  int floor = 0;
  int person = -1;
  Descriptor descriptor{};
};

class Simulator {
 public:
  Simulator(const SceneDescription& scene, World world, std::vector<Keyframe> keyframes)
      : scene_(scene),
        w_(std::move(world)),
        keyframes_(std::move(keyframes)),
        raycaster_(staticBoxes(), solidFrames(), w_.frames) {
    indexPlanes();
  }

  Dataset run(const std::function<void(std::size_t, std::size_t)>& progress) {
    Rng rng = streamFor(scene_.seed, 0, 1);
    makeLandmarks(rng);
    const std::size_t n = keyframes_.size();
    scans_.resize(n);
    features_.resize(n);
    detections_.resize(n);
    // Keyframes are independent; two threads interleave them.
    const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    std::atomic<std::size_t> done{0};
    for (unsigned t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        for (std::size_t k = t; k < n; k += threads) {
          simulateKeyframe(k);
          const std::size_t d = ++done;
          if (progress && t == 0) progress(d, n);
        }
      });
    }
    for (auto& th : pool) th.join();
    if (progress) progress(n, n);
    return assemble();
  }

 private:
  std::vector<Box> staticBoxes() const {
    std::vector<Box> boxes;
    for (const Solid& s : w_.solids) boxes.push_back(s.box);
    return boxes;
  }
  std::vector<int> solidFrames() const {
    std::vector<int> frames;
    for (const Solid& s : w_.solids) frames.push_back(s.frame);
    return frames;
  }

  // (frame, axis, sign, floor, offset in mm) -> plane id, to label the faces the rays hit (axis and offset in the
  // plane's frame, where it is axis-aligned).
  void indexPlanes() {
    for (const PlaneInfo& p : w_.planes) {
      const Plane3 local = p.plane.transformedBy(w_.frames[p.frame].pose().inverse());
      Eigen::Index axis;
      local.normal().cwiseAbs().maxCoeff(&axis);
      const int sign = local.normal()[axis] > 0 ? 1 : -1;
      const double offset = -local.distance() / local.normal()[axis];
      plane_index_[{p.frame, static_cast<int>(axis), sign, p.floor, std::lround(offset * 1000)}] = p.id;
    }
  }

  int floorAtHeight(double z) const {
    for (const FloorInfo& f : w_.floors) {
      if (z >= f.elevation - 1e-6 && z <= f.ceiling_z + 1e-6) return f.index;
    }
    return -1;
  }

  int planeOf(const Hit& h, const Solid& solid, const Vector3& point) const {
    const double c = h.sign > 0 ? solid.box.max[h.axis] : solid.box.min[h.axis];
    const int frame = h.axis == 2 ? 0 : solid.frame;  // floors and ceilings are level in every frame
    const auto it = plane_index_.find({frame, h.axis, h.sign, floorAtHeight(point.z()), std::lround(c * 1000)});
    if (it == plane_index_.end()) return -1;
    // A plane's face is only the part of the box face on that plane's floor; walls also face the door jambs.
    return it->second;
  }

  std::vector<Box> peopleAt(double t) const {
    std::vector<Box> boxes;
    for (const Person& p : w_.people) boxes.push_back(p.boxAt(t, w_.floors[p.floor].elevation));
    return boxes;
  }

  // ---------------------------------------------------------------- landmarks
  void addLandmark(const Vector3& p, const Vector3& n, int floor, int person, Rng& rng) {
    Landmark l;
    l.position = p;
    l.normal = n;
    l.floor = floor;
    l.person = person;
    // Appearance: one of `words` prototypes, drawn Zipf-like (a few common, many rare), plus a spread of its own.
    const int word = zipfWord(rng);
    const Descriptor& proto = prototypes_[word];
    const double spread = scene_.sensors.camera.descriptor_spread;
    for (int i = 0; i < kDescriptorSize; ++i) {
      l.descriptor[i] =
          static_cast<float>(std::max(0.0, proto[i] + spread * rng.normal() / std::sqrt(kDescriptorSize)));
    }
    normalize(l.descriptor);
    landmarks_.push_back(l);
  }

  static void normalize(Descriptor& d) {
    double s = 0;
    for (float v : d) s += static_cast<double>(v) * v;
    const double scale = s > 0 ? 1.0 / std::sqrt(s) : 0.0;
    for (float& v : d) v = static_cast<float>(v * scale);
  }

  int zipfWord(Rng& rng) const {
    const double u = rng.uniform() * zipf_cdf_.back();
    return static_cast<int>(std::upper_bound(zipf_cdf_.begin(), zipf_cdf_.end(), u) - zipf_cdf_.begin());
  }

  void makePrototypes(Rng& rng) {
    const int words = scene_.sensors.camera.words;
    prototypes_.resize(words);
    for (Descriptor& d : prototypes_) {
      // SIFT-like: non-negative, most bins small, a few large.
      for (float& v : d) v = static_cast<float>(std::pow(rng.uniform(), 3.0));
      normalize(d);
    }
    zipf_cdf_.resize(words);
    double sum = 0;
    for (int r = 0; r < words; ++r) zipf_cdf_[r] = (sum += 1.0 / (r + 10.0));
  }

  // Points on a rectangle of a face: origin, two edge vectors, in `frame`; skipped where `skip` says (door
  // openings, tested in the building frame).
  template <class Skip>
  void scatter(const Vector3& origin, const Vector3& e1, const Vector3& e2, const Vector3& normal, int floor,
               double density, Rng& rng, Skip skip, int person = -1, const Frame& frame = Frame{}) {
    const double area = e1.norm() * e2.norm();
    const int count = std::max(person >= 0 ? 3 : 1, static_cast<int>(std::lround(area * density)));
    const Vector2 n = frame.rotate(Vector2(normal.head<2>()));
    const Vector3 turned(n.x(), n.y(), normal.z());
    for (int i = 0; i < count; ++i) {
      const double b = rng.uniform(), a = rng.uniform();  // in this order (core/random.h's normal3 says why)
      const Vector3 p = frame.toBuilding(Vector3(origin + a * e1 + b * e2));
      if (!skip(p)) addLandmark(p, turned, floor, person, rng);
    }
  }

  void makeLandmarks(Rng& rng) {
    makePrototypes(rng);
    const double density = scene_.sensors.camera.point_density, h = w_.wall_thickness / 2;
    for (const Room& r : w_.rooms) {
      const FloorInfo& f = w_.floors[r.floor];
      const double z0 = f.elevation, dz = f.ceiling_z - f.elevation;
      auto inDoor = [&](const Vector3& building_p) {
        for (const Door& d : w_.doors) {
          if (d.floor != r.floor || (d.lintel && building_p.z() > z0 + w_.door_height)) continue;
          const Vector2 p = w_.frames[d.frame].fromBuilding(Vector2(building_p.head<2>()));
          const double along = d.wall_along_x ? p.x() - d.center.x() : p.y() - d.center.y();
          const double across = d.wall_along_x ? p.y() - d.center.y() : p.x() - d.center.x();
          if (std::abs(along) < d.width / 2 && std::abs(across) < h + 1e-6) return true;
        }
        for (const WallOpening& o : w_.openings) {
          if (o.floor != r.floor || building_p.z() > z0 + w_.door_height) continue;
          const Vector2 p = w_.frames[o.frame].fromBuilding(Vector2(building_p.head<2>()));
          const double along = o.wall_along_x ? p.x() - o.center.x() : p.y() - o.center.y();
          const double across = o.wall_along_x ? p.y() - o.center.y() : p.x() - o.center.x();
          if (std::abs(along) < o.width / 2 && std::abs(across) < h + 1e-6) return true;
        }
        return false;
      };
      const Frame& frame = w_.frames[r.frame];
      const Vector3 up(0, 0, dz);
      for (const BoundaryEdge& e : r.boundary) {  // each face, its ends drawn in by half a wall
        const double c = e.coordinate + e.inward * h, length = e.length() - 2 * h;
        if (e.along_x) {
          scatter({e.begin + h, c, z0}, {length, 0, 0}, up, e.inward * Vector3::UnitY(), r.floor, density, rng, inDoor,
                  -1, frame);
        } else {
          scatter({c, e.begin + h, z0}, {0, length, 0}, up, e.inward * Vector3::UnitX(), r.floor, density, rng, inDoor,
                  -1, frame);
        }
      }
    }
    auto none = [](const Vector3&) { return false; };
    for (const Object& o : w_.objects) boxLandmarks(o.box, o.floor, 2 * density, rng, none, -1, w_.frames[o.frame]);
    for (const Person& p : w_.people) {
      Box local;
      local.min = -0.5 * p.size;
      local.max = 0.5 * p.size;
      boxLandmarks(local, p.floor, 8.0, rng, none, p.id);
    }
  }

  template <class Skip>
  void boxLandmarks(const Box& b, int floor, double density, Rng& rng, Skip skip, int person,
                    const Frame& frame = Frame{}) {
    const Vector3 s = b.size();
    scatter(b.min, {0, s.y(), 0}, {0, 0, s.z()}, -Vector3::UnitX(), floor, density, rng, skip, person, frame);
    scatter({b.max.x(), b.min.y(), b.min.z()}, {0, s.y(), 0}, {0, 0, s.z()}, Vector3::UnitX(), floor, density, rng,
            skip, person, frame);
    scatter(b.min, {s.x(), 0, 0}, {0, 0, s.z()}, -Vector3::UnitY(), floor, density, rng, skip, person, frame);
    scatter({b.min.x(), b.max.y(), b.min.z()}, {s.x(), 0, 0}, {0, 0, s.z()}, Vector3::UnitY(), floor, density, rng,
            skip, person, frame);
    scatter({b.min.x(), b.min.y(), b.max.z()}, {s.x(), 0, 0}, {0, s.y(), 0}, Vector3::UnitZ(), floor, density, rng,
            skip, person, frame);
  }

  // ---------------------------------------------------------------- sensors
  void simulateKeyframe(std::size_t k) {
    const Keyframe& kf = keyframes_[k];
    const std::vector<Box> people = peopleAt(kf.time);
    lidar(k, kf, people);
    detect(k, kf, people);
    camera(k, kf, people);
  }

  void lidar(std::size_t k, const Keyframe& kf, const std::vector<Box>& people) {
    const LidarSpec& spec = scene_.sensors.lidar;
    Rng rng = streamFor(scene_.seed, k, 2);
    Scan& scan = scans_[k];
    const Matrix3 R = kf.pose.rotation().matrix();
    const Vector3 o = kf.pose.translation();
    const int azimuths = static_cast<int>(std::lround(360.0 / spec.horizontal_step_deg));
    for (int b = 0; b < spec.beams; ++b) {
      const double elevation =
          spec.beams == 1 ? 0.0 : deg2rad((-0.5 + static_cast<double>(b) / (spec.beams - 1)) * spec.vertical_fov_deg);
      for (int a = 0; a < azimuths; ++a) {
        const double azimuth = deg2rad(a * spec.horizontal_step_deg);
        const Vector3 local(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                            std::sin(elevation));
        Hit hit;
        if (!raycaster_.cast(o, R * local, spec.max_range, &hit, people)) continue;
        const double range = hit.distance + spec.noise * rng.normal();
        scan.points.push_back((local * range).cast<float>());
        label(hit, o + R * local * hit.distance, people, &scan);
      }
    }
  }

  void label(const Hit& hit, const Vector3& point, const std::vector<Box>& people, Scan* scan) const {
    if (hit.box < 0) {
      scan->labels.push_back(PointLabel::Person);
      scan->instances.push_back(-1 - hit.box);
      return;
    }
    const Solid& s = w_.solids[hit.box];
    (void)people;
    if (s.kind == SurfaceKind::Object) {
      scan->labels.push_back(PointLabel::Object);
      scan->instances.push_back(s.owner);
      return;
    }
    if (s.kind == SurfaceKind::Stairs) {
      scan->labels.push_back(PointLabel::Stairs);
      scan->instances.push_back(-1);
      return;
    }
    const int plane = planeOf(hit, s, point);
    PointLabel l = PointLabel::Wall;
    if (plane >= 0) {
      const SurfaceKind kind = w_.planes[plane].kind;
      l = kind == SurfaceKind::Floor     ? PointLabel::Floor
          : kind == SurfaceKind::Ceiling ? PointLabel::Ceiling
                                         : PointLabel::Wall;
    } else if (hit.axis == 2) {
      l = hit.sign > 0 ? PointLabel::Floor : PointLabel::Ceiling;
    }
    scan->labels.push_back(l);
    scan->instances.push_back(plane);
  }

  bool visibleAlong(const Vector3& from, const Vector3& to, int expect_solid, int expect_person,
                    const std::vector<Box>& people) const {
    const Vector3 d = to - from;
    const double dist = d.norm();
    Hit hit;
    if (!raycaster_.cast(from, d / dist, dist + 1e-3, &hit, people)) return true;
    if (hit.distance >= dist - 2e-3) return true;  // the first thing hit is the point's own surface
    if (expect_solid >= 0 && hit.box >= 0 && w_.solids[hit.box].owner == expect_solid &&
        w_.solids[hit.box].kind == SurfaceKind::Object) {
      return true;
    }
    return expect_person >= 0 && hit.box == -1 - expect_person;
  }

  void camera(std::size_t k, const Keyframe& kf, const std::vector<Box>& people) {
    const CameraSpec& c = scene_.sensors.camera;
    Rng rng = streamFor(scene_.seed, k, 3);
    const SE3 T_bc = kf.pose * T_body_camera_;
    const SE3 T_cb = T_bc.inverse();
    const Vector3 eye = T_bc.translation();
    struct Seen {
      double distance;
      std::size_t landmark;
      Vector2 uv;
    };
    std::vector<Seen> seen;
    for (std::size_t i = 0; i < landmarks_.size(); ++i) {
      const Landmark& l = landmarks_[i];
      if (std::abs(l.floor - kf.floor) > 1) continue;
      Vector3 p = l.position;
      if (l.person >= 0) p += people[l.person].center();
      const Vector3 pc = T_cb * p;
      if (pc.z() < 0.2 || pc.norm() > c.max_range) continue;
      const Vector2 uv(c.fx * pc.x() / pc.z() + c.cx, c.fy * pc.y() / pc.z() + c.cy);
      if (uv.x() < 0 || uv.y() < 0 || uv.x() > c.width - 1 || uv.y() > c.height - 1) continue;
      if (l.normal.dot(eye - p) <= 0) continue;
      seen.push_back({pc.norm(), i, uv});
    }
    std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) {
      return a.distance != b.distance ? a.distance < b.distance : a.landmark < b.landmark;
    });
    auto& out = features_[k];
    for (const Seen& s : seen) {
      if (static_cast<int>(out.size()) >= c.max_features) break;
      const Landmark& l = landmarks_[s.landmark];
      Vector3 p = l.position;
      if (l.person >= 0) p += people[l.person].center();
      // Offset the target slightly off the surface, towards the eye, so the surface itself does not occlude it.
      if (!visibleAlong(eye, p + 1e-4 * (eye - p).normalized(), -1, l.person, people)) continue;
      FeatureObservation f;
      f.keyframe = static_cast<std::uint32_t>(k);
      f.landmark = static_cast<std::int64_t>(s.landmark);
      f.u = static_cast<float>(s.uv.x() + c.pixel_noise * rng.normal());
      f.v = static_cast<float>(s.uv.y() + c.pixel_noise * rng.normal());
      for (int i = 0; i < kDescriptorSize; ++i) {
        f.descriptor[i] = static_cast<float>(
            std::max(0.0, l.descriptor[i] + c.descriptor_noise * rng.normal() / std::sqrt(kDescriptorSize)));
      }
      normalize(f.descriptor);
      semantic(k, &f);
      out.push_back(f);
    }
  }

  // The detection box a feature falls in, with a confidence falling off (Gaussian) from the box centre.
  void semantic(std::size_t k, FeatureObservation* f) const {
    const CameraSpec& c = scene_.sensors.camera;
    double best = 0;
    for (const Detection& d : detections_[k]) {
      double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
      for (int corner = 0; corner < 8; ++corner) {
        const Vector3 off((corner & 1 ? 0.5 : -0.5) * d.size.x(), (corner & 2 ? 0.5 : -0.5) * d.size.y(),
                          (corner & 4 ? 0.5 : -0.5) * d.size.z());
        const Vector3 p = d.position + off;
        if (p.z() < 0.05) continue;
        const double u = c.fx * p.x() / p.z() + c.cx, v = c.fy * p.y() / p.z() + c.cy;
        u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
      }
      if (!(f->u >= u0 && f->u <= u1 && f->v >= v0 && f->v <= v1)) continue;
      const double du = (f->u - 0.5 * (u0 + u1)) / (0.5 * (u1 - u0)), dv = (f->v - 0.5 * (v0 + v1)) / (0.5 * (v1 - v0));
      const auto top = std::max_element(d.probabilities.begin(), d.probabilities.end());
      const double p = *top * std::exp(-0.5 * (du * du + dv * dv) / 0.25);
      if (p > best) {
        best = p;
        f->semantic_class = static_cast<std::int32_t>(top - d.probabilities.begin());
        f->semantic_probability = static_cast<float>(p);
      }
    }
  }

  // Class probabilities: the shown class (the true one, or with confusion_probability a look-alike) gets a
  // confidence in [0.5, 0.95]; a look-alike class shares most of the rest.
  std::vector<double> classProbabilities(int label, Rng& rng) const {
    static const int look_alike[] = {2, 6, 0, 2, 6, 0, 1, 5};  // chair~sofa, table~cabinet, ... person~plant
    const std::size_t n = classNames().size();
    int shown = label;
    if (rng.uniform() < scene_.sensors.detector.confusion_probability) shown = look_alike[label];
    std::vector<double> p(n, 0.0);
    const double confidence = rng.uniform(0.5, 0.95);
    const int second = shown == label ? look_alike[label] : label;
    p[shown] = confidence;
    p[second] += 0.6 * (1 - confidence);
    for (std::size_t i = 0; i < n; ++i) p[i] += 0.4 * (1 - confidence) / n;
    return p;
  }

  void detect(std::size_t k, const Keyframe& kf, const std::vector<Box>& people) {
    const DetectorSpec& spec = scene_.sensors.detector;
    const CameraSpec& c = scene_.sensors.camera;
    Rng rng = streamFor(scene_.seed, k, 4);
    const SE3 T_bc = kf.pose * T_body_camera_;
    const SE3 T_cb = T_bc.inverse();
    const Vector3 eye = T_bc.translation();
    // A box axis-aligned in `frame`, seen from the camera.
    auto consider = [&](const Box& box, const Frame& frame, int label, int object, int person) {
      const Vector3 centre = frame.toBuilding(box.center());
      const Vector3 pc = T_cb * centre;
      if (pc.z() < 0.3 || pc.norm() > spec.max_range) return;
      const double u = c.fx * pc.x() / pc.z() + c.cx, v = c.fy * pc.y() / pc.z() + c.cy;
      if (u < 0 || v < 0 || u > c.width - 1 || v > c.height - 1) return;
      if (!visibleAlong(eye, centre, object, person, people)) return;
      if (rng.uniform() >= spec.detection_probability) return;
      Detection d;
      d.keyframe = static_cast<std::uint32_t>(k);
      d.probabilities = classProbabilities(label, rng);
      d.position = pc + rng.normal3(spec.position_noise * pc.norm());
      // Size in the camera frame's axes: the box is axis-aligned in its frame.
      const Matrix3 R_camera_box = T_cb.rotation().matrix() * frame.pose().rotation().matrix();
      const Vector3 s = R_camera_box.cwiseAbs() * box.size();
      d.size = s.cwiseProduct(Vector3::Ones() + rng.normal3(spec.size_noise)).cwiseAbs();
      d.object = object;
      d.person = person;
      detections_[k].push_back(d);
    };
    for (const Object& o : w_.objects) {
      if (o.floor == kf.floor) consider(o.box, w_.frames[o.frame], o.label, o.id, -1);
    }
    for (const Person& p : w_.people) {
      if (p.floor == kf.floor) consider(people[p.id], Frame{}, kPersonClass, -1, p.id);
    }
    // False positives: Poisson count, random class and place in view.
    int fp = 0;
    for (double l = std::exp(-spec.false_positives_per_frame), p = rng.uniform(); p > l; p *= rng.uniform()) ++fp;
    for (int i = 0; i < fp; ++i) {
      const int label = static_cast<int>(rng.index(kPersonClass));
      const double z = rng.uniform(1.0, spec.max_range);
      Detection d;
      d.keyframe = static_cast<std::uint32_t>(k);
      d.probabilities = classProbabilities(label, rng);
      const double v = rng.uniform(0, c.height), u = rng.uniform(0, c.width);  // in this order (see normal3)
      d.position = Vector3((u - c.cx) * z / c.fx, (v - c.cy) * z / c.fy, z);
      d.size = Vector3(0.5, 0.5, 0.5) * rng.uniform(0.5, 2.0);
      detections_[k].push_back(d);
    }
  }

  // ---------------------------------------------------------------- odometry, revisits, output
  std::vector<SE3> odometry(const std::vector<SE3>& truth) const {
    const OdometrySpec& o = scene_.sensors.odometry;
    std::vector<SE3> out{truth.front()};
    for (std::size_t k = 1; k < truth.size(); ++k) {
      Rng rng = streamFor(scene_.seed, k, 5);
      const SE3 rel = truth[k - 1].between(truth[k]);
      const double d = rel.translation().norm();
      const double st = std::max(o.min_translation_noise, o.translation_noise * d);
      const double sr = deg2rad(std::max(o.min_rotation_noise_deg, o.rotation_noise_deg * d));
      Vector6 xi;
      xi << rng.normal3(st), rng.normal3(sr);
      out.push_back(out.back() * (rel * SE3::exp(xi)));
    }
    return out;
  }

  std::vector<std::pair<int, int>> revisits(const std::vector<SE3>& poses) const {
    std::vector<std::vector<std::int64_t>> seen(keyframes_.size());
    for (std::size_t k = 0; k < keyframes_.size(); ++k) {
      for (const FeatureObservation& f : features_[k]) {
        if (landmarks_[f.landmark].person < 0) seen[k].push_back(f.landmark);
      }
      std::sort(seen[k].begin(), seen[k].end());
    }
    std::vector<std::pair<int, int>> out;
    const double max_angle = deg2rad(kRevisitMaxAngleDeg);
    for (std::size_t j = 0; j < keyframes_.size(); ++j) {
      for (std::size_t i = 0; i + kRevisitMinFrames <= j; ++i) {
        if (keyframes_[i].floor != keyframes_[j].floor) continue;
        if (keyframes_[j].time - keyframes_[i].time < kRevisitMinSeconds) continue;
        if ((poses[i].translation() - poses[j].translation()).norm() > kRevisitMaxDistance) continue;
        if (poses[i].rotation().between(poses[j].rotation()).log().norm() > max_angle) continue;
        std::vector<std::int64_t> common;
        std::set_intersection(seen[i].begin(), seen[i].end(), seen[j].begin(), seen[j].end(),
                              std::back_inserter(common));
        if (static_cast<int>(common.size()) >= kRevisitMinSharedPoints)
          out.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
    return out;
  }

  GroundTruth truth(const std::vector<SE3>& poses) const;
  Dataset assemble();

  const SceneDescription& scene_;
  World w_;
  std::vector<Keyframe> keyframes_;
  Raycaster raycaster_;
  SE3 T_body_camera_ = bodyToCamera();
  std::map<std::tuple<int, int, int, int, long>, int> plane_index_;
  std::vector<Descriptor> prototypes_;
  std::vector<double> zipf_cdf_;
  std::vector<Landmark> landmarks_;
  std::vector<Scan> scans_;
  std::vector<std::vector<FeatureObservation>> features_;
  std::vector<std::vector<Detection>> detections_;
};

GroundTruth Simulator::truth(const std::vector<SE3>& poses) const {
  const SE3& T = w_.T_world_building;
  const double yaw = deg2rad(scene_.building.yaw_deg);
  GroundTruth g;
  g.poses = poses;
  g.building_yaw = yaw;
  for (const Keyframe& k : keyframes_) {
    g.keyframe_floor.push_back(k.floor);
    g.keyframe_room.push_back(k.room);
  }
  auto world2 = [&](double x, double y) { return Vector2((T * Vector3(x, y, 0)).head<2>()); };
  for (const FloorInfo& f : w_.floors) {
    g.floors.push_back({f.index, f.elevation + T.translation().z(), f.height, f.ceiling_z + T.translation().z()});
  }
  for (const Room& r : w_.rooms) {
    GroundTruth::Room out;
    out.id = r.id;
    out.floor = r.floor;
    out.name = r.name;
    out.type = toString(r.type);
    out.use = toString(r.use);
    const Frame& frame = w_.frames[r.frame];
    for (const Vector2& corner : outline(r.parts)) {
      const Vector2 q = frame.toBuilding(corner);
      out.footprint.push_back(world2(q.x(), q.y()));
    }
    const FloorInfo& f = w_.floors[r.floor];
    const Vector2 c = frame.toBuilding(centroid(r.parts));
    out.center = T * Vector3(c.x(), c.y(), 0.5 * (f.elevation + f.ceiling_z));
    out.walls = r.walls;
    g.rooms.push_back(out);
  }
  for (const PlaneInfo& p : w_.planes) {
    const Plane3 world = p.plane.transformedBy(T);
    g.planes.push_back({p.id, p.floor, toString(p.kind), world.normal(), world.distance(), p.rooms});
  }
  for (const Object& o : w_.objects) {
    Vector3 size = o.box.size();
    const int quarter = static_cast<int>(std::lround(o.yaw / (M_PI / 2))) % 4;
    if (quarter % 2) std::swap(size.x(), size.y());
    const Frame& frame = w_.frames[o.frame];
    g.objects.push_back({o.id, o.label, o.room, o.floor, T * frame.toBuilding(o.box.center()), size,
                         wrapAngle(yaw + frame.yaw + o.yaw)});
  }
  for (const Door& d : w_.doors) {
    const Vector2 c = w_.frames[d.frame].toBuilding(d.center);
    g.doors.push_back({d.floor, d.room_a, d.room_b, T * Vector3(c.x(), c.y(), w_.floors[d.floor].elevation), d.width});
  }
  for (const Person& p : w_.people) {
    GroundTruth::Person out;
    out.id = p.id;
    out.floor = p.floor;
    out.kind = p.kind;
    for (const Vector2& q : p.path) out.path.push_back(world2(q.x(), q.y()));
    out.speed = p.speed;
    out.phase = p.phase;
    for (const PersonLeg& l : p.legs)
      out.legs.push_back({l.t0, l.t1, world2(l.from.x(), l.from.y()), world2(l.to.x(), l.to.y())});
    out.size = p.size;
    g.people.push_back(out);
  }
  for (std::size_t i = 0; i < landmarks_.size(); ++i) {
    const Landmark& l = landmarks_[i];
    const Vector3 p = l.person >= 0 ? Vector3(T.rotation() * l.position) : Vector3(T * l.position);
    g.landmarks.push_back({static_cast<std::int64_t>(i), p, l.person});
  }
  g.revisits = revisits(poses);
  return g;
}

Dataset Simulator::assemble() {
  Dataset d;
  const CameraSpec& c = scene_.sensors.camera;
  const OdometrySpec& o = scene_.sensors.odometry;
  d.info.name = scene_.name;
  d.info.seed = scene_.seed;
  d.info.class_names = classNames();
  d.info.camera = {c.width, c.height, c.fx, c.fy, c.cx, c.cy};
  d.info.T_body_camera = T_body_camera_;
  d.info.odometry_translation_noise = o.translation_noise;
  d.info.odometry_rotation_noise = deg2rad(o.rotation_noise_deg);
  d.info.odometry_min_translation_noise = o.min_translation_noise;
  d.info.odometry_min_rotation_noise = deg2rad(o.min_rotation_noise_deg);
  d.info.lidar_noise = scene_.sensors.lidar.noise;
  d.info.pixel_noise = c.pixel_noise;
  d.info.detection_position_noise = scene_.sensors.detector.position_noise;
  d.info.detection_size_noise = scene_.sensors.detector.size_noise;
  std::vector<SE3> poses;
  for (const Keyframe& k : keyframes_) {
    d.timestamps.push_back(k.time);
    poses.push_back(w_.T_world_building * k.pose);
  }
  d.odometry = odometry(poses);
  d.scans = std::move(scans_);
  for (auto& f : features_) d.features.insert(d.features.end(), f.begin(), f.end());
  for (auto& det : detections_) d.detections.insert(d.detections.end(), det.begin(), det.end());
  // features_ stays available for revisits (computed from the per-keyframe lists).
  d.truth = truth(poses);
  return d;
}

}  // namespace

Simulation simulate(const SceneDescription& scene, const std::function<void(std::size_t, std::size_t)>& progress) {
  Rng rng(scene.seed);
  World world = buildWorld(scene, rng);
  const std::vector<Waypoint> route = planRoute(world, scene.trajectory, rng);
  placeObjects(world, route, scene.objects, rng);
  std::vector<Keyframe> keyframes = sampleKeyframes(world, route, scene.trajectory);
  placePeople(world, scene.people, keyframes.empty() ? 0.0 : keyframes.back().time, rng);
  Simulation out;
  out.world = world;
  out.keyframes = keyframes;
  Simulator simulator(scene, std::move(world), std::move(keyframes));
  out.dataset = simulator.run(progress);
  return out;
}

}  // namespace strata::sim
