// strata.simulate (a scene by name, file or YAML text), strata.run (the mapper as `strata run` runs it, with its
// options and its summary), and strata.Mapper (keyframes fed one by one from Python).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>

#include "bindings.h"
#include "map_dataset.h"
#include "pose_matrix.h"
#include "strata/core/errors.h"
#include "strata/eval/dataset_adapter.h"
#include "strata/mapping/mapper.h"
#include "strata/sim/scene.h"
#include "strata/sim/simulator.h"

namespace py = pybind11;

namespace strata::python {
namespace {

py::object fromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::vector<Matrix4> matrices(const std::vector<SE3>& poses) {
  std::vector<Matrix4> out;
  out.reserve(poses.size());
  for (const SE3& T : poses) out.push_back(T.matrix());
  return out;
}

// A scene as Python may give it: a built-in name, a YAML file, or the YAML text itself.
sim::SceneDescription sceneOf(const std::string& scene) {
  if (scene.find('\n') != std::string::npos) return sim::parseScene(scene, "<scene text>");
  return sim::sceneByNameOrPath(scene);
}

struct PyDataset {
  sim::Dataset dataset;
  std::unique_ptr<eval::DatasetAdapter> adapter;  // made on first use, once the dataset has its place in Python
};

py::list detectionsOf(const std::vector<ObjectMeasurement>& objects) {
  py::list out;
  for (const ObjectMeasurement& m : objects) {
    py::dict d;
    d["position"] = m.position;
    d["size"] = m.size;
    d["probabilities"] = m.probabilities;
    d["covariance"] = m.covariance;
    out.append(d);
  }
  return out;
}

// Keyframe k as the mapper takes it, with the dataset's sensor models (eval::DatasetAdapter): the arguments of
// Mapper.add_keyframe.
py::dict keyframeOf(PyDataset& d, std::size_t k) {
  if (k >= d.dataset.odometry.size()) throw InvalidArgument("no keyframe " + std::to_string(k));
  if (!d.adapter) d.adapter = std::make_unique<eval::DatasetAdapter>(d.dataset, MapperOptions{});
  const KeyframeInput in = d.adapter->keyframe(k);
  py::array_t<float> scan({static_cast<py::ssize_t>(in.scan.size()), py::ssize_t{3}});
  auto a = scan.mutable_unchecked<2>();
  for (std::size_t i = 0; i < in.scan.size(); ++i) {
    for (int j = 0; j < 3; ++j) a(i, j) = in.scan[i][j];
  }
  py::dict out;
  out["odometry"] = Matrix4(in.odometry.matrix());
  out["scan"] = scan;
  out["odometry_information"] = in.odometry_information;
  out["T_body_lidar"] = Matrix4(in.T_body_lidar.matrix());
  out["detections"] = detectionsOf(in.objects);
  out["timestamp"] = in.timestamp ? py::cast(*in.timestamp) : py::none();
  return out;
}

py::dict summaryOf(const OptimizationSummary& s) {
  py::dict d;
  d["iterations"] = s.iterations;
  d["initial_cost"] = s.initial_cost;
  d["final_cost"] = s.final_cost;
  d["seconds"] = s.seconds;
  d["termination"] = s.termination;
  d["converged"] = s.converged;
  return d;
}

py::list warningsOf(const std::vector<InputWarning>& warnings) {
  py::list out;
  for (const InputWarning& w : warnings) {
    py::dict d;
    d["keyframe"] = w.keyframe;
    d["problem"] = toString(w.problem);
    d["message"] = w.message;
    out.append(d);
  }
  return out;
}

std::vector<Eigen::Vector3f> scanOf(const py::array_t<float, py::array::c_style | py::array::forcecast>& scan) {
  if (scan.size() == 0) return {};
  if (scan.ndim() != 2 || scan.shape(1) != 3) throw InvalidArgument("a scan is an N x 3 array of points");
  const auto a = scan.unchecked<2>();
  std::vector<Eigen::Vector3f> points(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) points[i] = Eigen::Vector3f(a(i, 0), a(i, 1), a(i, 2));
  return points;
}

ObjectMeasurement detectionOf(const py::dict& d) {
  ObjectMeasurement m;
  m.position = d["position"].cast<Vector3>();
  m.size = d.contains("size") ? d["size"].cast<Vector3>() : Vector3::Zero();
  m.probabilities = d["probabilities"].cast<std::vector<double>>();
  if (d.contains("covariance")) m.covariance = d["covariance"].cast<Matrix3>();
  return m;
}

// The mapper fed from Python, keyframe by keyframe.
class PyMapper {
 public:
  PyMapper(const std::string& layers, const std::vector<std::string>& class_names, const std::string& association,
           bool landmarks, bool semantic_weights, const std::optional<Matrix4>& first_pose)
      : mapper_(options(layers, class_names, association, landmarks, semantic_weights),
                first_pose ? se3Of(*first_pose) : SE3()) {}

  py::dict addKeyframe(const Matrix4& odometry,
                       const py::array_t<float, py::array::c_style | py::array::forcecast>& scan,
                       const std::optional<Matrix6>& information, const std::optional<Matrix4>& T_body_lidar,
                       const std::vector<py::dict>& detections, std::optional<double> timestamp) {
    KeyframeInput input;
    input.odometry = se3Of(odometry);
    if (information) input.odometry_information = *information;
    input.scan = scanOf(scan);
    if (T_body_lidar) input.T_body_lidar = se3Of(*T_body_lidar);
    for (const py::dict& d : detections) input.objects.push_back(detectionOf(d));
    input.timestamp = timestamp;
    KeyframeReport r;
    {
      py::gil_scoped_release release;
      r = mapper_.addKeyframe(input);
    }
    py::dict d;
    d["milliseconds"] = r.milliseconds;
    d["planes_observed"] = r.planes_observed;
    d["planes_new"] = r.planes_new;
    d["planes_associated"] = r.planes_associated;
    d["warnings"] = warningsOf(r.warnings);
    return d;
  }
  py::dict optimize() {
    OptimizationSummary s;
    {
      py::gil_scoped_release release;
      s = mapper_.optimizeGlobal();
    }
    return summaryOf(s);
  }
  std::size_t keyframes() const { return mapper_.keyframes(); }
  std::vector<Matrix4> poses() const { return matrices(mapper_.poses()); }
  SceneGraph sceneGraph() const { return mapper_.scene(); }
  py::list warnings() const { return warningsOf(mapper_.warnings()); }

 private:
  static MapperOptions options(const std::string& layers, const std::vector<std::string>& class_names,
                               const std::string& association, bool landmarks, bool semantic_weights) {
    MapperOptions o;
    o.layers = parseMapperLayers(layers);
    o.objects.class_names = class_names;
    o.objects.association = parseObjectAssociation(association);
    o.landmarks.enabled = landmarks;
    o.semantic_weights = semantic_weights;
    validate(o);
    return o;
  }
  Mapper mapper_;
};

cli::RunArguments runArguments(const std::string& input, const std::string& output, const std::string& layers,
                               const std::string& loops, const std::string& vocabulary, const std::string& association,
                               const std::string& semantic_weights, const std::string& landmarks,
                               const std::string& loop_validation, int loop_delay,
                               const std::vector<std::string>& sensor_faults) {
  cli::RunArguments a;
  a.input = input;
  a.output = output;
  a.layers = layers;
  a.loops = loops;
  a.vocabulary = vocabulary;
  a.association = association;
  a.semantic_weights = semantic_weights;
  a.landmarks = landmarks;
  a.loop_validation = loop_validation;
  a.loop_delay = loop_delay;
  a.sensor_faults = sensor_faults;
  // What `strata run` checks on its command line (CLI11's IsMember), here as errors Python can catch.
  const auto oneOf = [](const std::string& name, const std::string& value, std::initializer_list<const char*> allowed) {
    for (const char* v : allowed) {
      if (value == v) return;
    }
    throw InvalidArgument(name + " cannot be '" + value + "'");
  };
  oneOf("loops", loops, {"on", "off"});
  oneOf("semantic_weights", semantic_weights, {"on", "off", "truth"});
  oneOf("landmarks", landmarks, {"on", "off"});
  oneOf("loop_validation", loop_validation, {"on", "off"});
  return a;
}

}  // namespace

void bindMapping(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset", "A recording: odometry, lidar scans, camera features, detections, ground truth")
      .def_property_readonly("name", [](const PyDataset& d) { return d.dataset.info.name; })
      .def_property_readonly("keyframes", [](const PyDataset& d) { return d.dataset.odometry.size(); })
      .def_property_readonly("has_truth", [](const PyDataset& d) { return d.dataset.truth.has_value(); })
      .def_property_readonly("timestamps", [](const PyDataset& d) { return d.dataset.timestamps; })
      .def_property_readonly(
          "T_body_lidar", [](const PyDataset& d) { return Matrix4(d.dataset.info.T_body_lidar.matrix()); },
          "Where the lidar sits on the body (4 x 4)")
      .def_property_readonly(
          "odometry", [](const PyDataset& d) { return matrices(d.dataset.odometry); },
          "Dead-reckoned world poses (4 x 4), one per keyframe")
      .def_property_readonly("truth_poses",
                             [](const PyDataset& d) {
                               return d.dataset.truth ? matrices(d.dataset.truth->poses) : std::vector<Matrix4>{};
                             })
      .def(
          "scan",
          [](const PyDataset& d, std::size_t k) {
            if (k >= d.dataset.scans.size()) throw InvalidArgument("no scan " + std::to_string(k));
            const auto& points = d.dataset.scans[k].points;
            py::array_t<float> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < points.size(); ++i) {
              for (int j = 0; j < 3; ++j) a(i, j) = points[i][j];
            }
            return out;
          },
          py::arg("keyframe"), "A keyframe's lidar points (N x 3, lidar frame)")
      .def("keyframe", &keyframeOf, py::arg("keyframe"),
           "Keyframe k as `strata run` gives it to the mapper (the dataset's sensor models): a dict of the "
           "arguments of Mapper.add_keyframe")
      .def_property_readonly("class_names", [](const PyDataset& d) { return d.dataset.info.class_names; })
      .def(
          "write", [](const PyDataset& d, const std::string& dir) { sim::writeDataset(dir, d.dataset); },
          py::arg("directory"), "Writes the dataset (strata simulate -o)");
  m.def(
      "simulate",
      [](const std::string& scene, std::optional<std::uint64_t> seed, const std::string& output) {
        sim::SceneDescription description = sceneOf(scene);
        if (seed) description.seed = *seed;
        PyDataset d;
        {
          py::gil_scoped_release release;
          d.dataset = sim::simulate(description).dataset;
        }
        if (!output.empty()) sim::writeDataset(output, d.dataset);
        return d;
      },
      py::arg("scene"), py::arg("seed") = py::none(), py::arg("output") = "",
      "Simulates a scene (small, office, tower, dynamic, a YAML file, or YAML text); writes it when output is given");
  m.def(
      "run",
      [](const py::object& input, const std::string& output, const std::string& layers, const std::string& loops,
         const std::string& vocabulary, const std::string& association, const std::string& semantic_weights,
         const std::string& landmarks, const std::string& loop_validation, int loop_delay,
         const std::vector<std::string>& sensor_faults) {
        const bool given = py::isinstance<PyDataset>(input);
        const std::string name = given ? input.cast<const PyDataset&>().dataset.info.name : input.cast<std::string>();
        const cli::RunArguments args =
            runArguments(name, output, layers, loops, vocabulary, association, semantic_weights, landmarks,
                         loop_validation, loop_delay, sensor_faults);
        std::unique_ptr<cli::MappedDataset> mapped;
        {
          py::gil_scoped_release release;
          mapped = std::make_unique<cli::MappedDataset>(
              given ? cli::mapDataset(input.cast<const PyDataset&>().dataset, args, 0.0) : cli::mapDataset(args));
        }
        return py::make_tuple(fromJson(mapped->summary_json), std::move(mapped->run.scene));
      },
      py::arg("input"), py::arg("output") = "", py::arg("layers") = "full", py::arg("loops") = "on",
      py::arg("vocabulary") = "", py::arg("association") = "dp", py::arg("semantic_weights") = "on",
      py::arg("landmarks") = "on", py::arg("loop_validation") = "on", py::arg("loop_delay") = -1,
      py::arg("sensor_faults") = std::vector<std::string>{},
      "Runs the mapper as `strata run` does on a scene name, scene file, dataset directory or Dataset; returns "
      "(the --json summary as a dict, the map as a SceneGraph); writes the map when output is given");
  py::class_<PyMapper>(m, "Mapper", "The mapper, fed one keyframe at a time")
      .def(py::init<const std::string&, const std::vector<std::string>&, const std::string&, bool, bool,
                    const std::optional<Matrix4>&>(),
           py::arg("layers") = "full", py::arg("class_names") = std::vector<std::string>{},
           py::arg("association") = "dp", py::arg("landmarks") = false, py::arg("semantic_weights") = true,
           py::arg("first_pose") = py::none())
      .def("add_keyframe", &PyMapper::addKeyframe, py::arg("odometry"), py::arg("scan"),
           py::arg("odometry_information") = py::none(), py::arg("T_body_lidar") = py::none(),
           py::arg("detections") = std::vector<py::dict>{}, py::arg("timestamp") = py::none(),
           "Adds a keyframe: odometry is the measured step T_{k-1}^-1 T_k (4 x 4), scan an N x 3 array in the "
           "lidar frame, detections dicts of position, size, probabilities (and covariance), body frame")
      .def("optimize", &PyMapper::optimize, "The global optimization; its summary")
      .def_property_readonly("keyframes", &PyMapper::keyframes)
      .def("poses", &PyMapper::poses, "Each keyframe's world pose (4 x 4)")
      .def("scene_graph", &PyMapper::sceneGraph, "A copy of the map")
      .def_property_readonly("warnings", &PyMapper::warnings);
}

}  // namespace strata::python
