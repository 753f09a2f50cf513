// strata.PoseGraph (2-D or 3-D, from a g2o/TORO file or built in Python), read_pose_graph, write_g2o, optimize
// with the objectives, initializations, solvers and robust methods of `strata optimize`.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <variant>

#include "bindings.h"
#include "pose_matrix.h"
#include "strata/core/errors.h"
#include "strata/graph/certificate.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/graph/robust_pose_graph.h"
#include "strata/io/g2o.h"

namespace py = pybind11;

namespace strata::python {
namespace {

using AnyPoseGraph = std::variant<PoseGraph2D, PoseGraph3D>;

Pose2 pose2Of(const Vector3& v) { return Pose2(v.x(), v.y(), v.z()); }
py::object poseObject(const SE3& T) { return py::cast(Matrix4(T.matrix())); }
py::object poseObject(const Pose2& p) { return py::cast(Vector3(p.x(), p.y(), p.theta())); }

py::dict posesDict(const std::map<std::uint64_t, SE3>& poses) {
  py::dict d;
  for (const auto& [id, T] : poses) d[py::int_(id)] = poseObject(T);
  return d;
}
py::dict posesDict(const std::map<std::uint64_t, Pose2>& poses) {
  py::dict d;
  for (const auto& [id, p] : poses) d[py::int_(id)] = poseObject(p);
  return d;
}

// The Python face of a pose graph of either dimension.
class PyPoseGraph {
 public:
  explicit PyPoseGraph(int dimension) {
    if (dimension == 2) graph_ = PoseGraph2D{};
    else if (dimension == 3) graph_ = PoseGraph3D{};
    else throw InvalidArgument("a pose graph is 2- or 3-dimensional, not " + std::to_string(dimension));
  }
  explicit PyPoseGraph(AnyPoseGraph graph) : graph_(std::move(graph)) {}

  int dimension() const { return graph_.index() == 0 ? 2 : 3; }
  const AnyPoseGraph& graph() const { return graph_; }

  void addPose(std::uint64_t id, const py::object& pose) {
    if (auto* g = std::get_if<PoseGraph3D>(&graph_)) g->poses[id] = se3Of(pose.cast<Matrix4>());
    else std::get<PoseGraph2D>(graph_).poses[id] = pose2Of(pose.cast<Vector3>());
  }
  void addEdge(std::uint64_t from, std::uint64_t to, const py::object& measurement, const py::object& information) {
    if (auto* g = std::get_if<PoseGraph3D>(&graph_)) {
      PoseGraph3D::Edge e{from, to, se3Of(measurement.cast<Matrix4>()), Matrix6::Identity(), 0};
      if (!information.is_none()) e.information = information.cast<Matrix6>();
      g->edges.push_back(e);
    } else {
      PoseGraph2D::Edge e{from, to, pose2Of(measurement.cast<Vector3>()), Matrix3::Identity(), 0};
      if (!information.is_none()) e.information = information.cast<Matrix3>();
      std::get<PoseGraph2D>(graph_).edges.push_back(e);
    }
  }
  void fix(std::uint64_t id) {
    std::visit([&](auto& g) { g.fixed.insert(id); }, graph_);
  }
  py::dict poses() const {
    return std::visit([](const auto& g) { return posesDict(g.poses); }, graph_);
  }
  py::list edges() const {
    py::list out;
    std::visit(
        [&](const auto& g) {
          for (const auto& e : g.edges) {
            py::dict d;
            d["from"] = e.from;
            d["to"] = e.to;
            d["measurement"] = poseObject(e.measurement);
            d["information"] = e.information;
            d["line"] = e.line;
            out.append(d);
          }
        },
        graph_);
    return out;
  }
  std::set<std::uint64_t> fixed() const {
    return std::visit([](const auto& g) { return g.fixed; }, graph_);
  }

 private:
  AnyPoseGraph graph_;
};

struct OptimizeSettings {
  std::string objective, init, solver, robust;
  int max_iterations = 100, threads = 0;
  bool certify = false, all_edges_suspect = false;
  double inlier_chi2 = 0;
};

template <class PoseT>
py::dict optimizeGraph(const PoseGraph<PoseT>& graph, const OptimizeSettings& s) {
  PoseGraphOptions options;
  options.objective = parseObjective(s.objective);
  options.initialization = parseInitialization(s.init);
  options.solver = parsePoseGraphSolver(s.solver);
  options.optimizer.max_iterations = s.max_iterations;
  options.optimizer.num_threads = s.threads;
  GncOptions gnc;
  gnc.all_edges_suspect = s.all_edges_suspect;
  gnc.inlier_chi2 = s.inlier_chi2;
  RobustPoseGraphResult<PoseT> robust;
  {
    py::gil_scoped_release release;
    robust = optimizeRobustPoseGraph(graph, options, parseRobustMethod(s.robust), gnc);
  }
  const PoseGraphResult<PoseT>& r = robust.result;
  py::dict d;
  d["poses"] = posesDict(r.poses);
  d["dimension"] = PoseTraits<PoseT>::kDimension;
  d["edges"] = graph.edges.size();
  d["objective"] = s.objective;
  d["init"] = s.init;
  d["solver"] = s.solver;
  d["robust"] = s.robust;
  d["initial_cost"] = r.summary.initial_cost;
  d["final_cost"] = r.summary.final_cost;
  d["chi2"] = r.chi2;
  d["sesync_cost"] = std::isfinite(r.sesync_cost) ? py::cast(r.sesync_cost) : py::none();
  d["iterations"] = r.summary.iterations;
  d["converged"] = r.summary.converged;
  d["termination"] = r.summary.termination;
  d["message"] = r.summary.message;
  d["init_seconds"] = r.init_seconds;
  d["solve_seconds"] = r.solve_seconds;
  py::list rejected;
  for (std::size_t k : robust.rejected) rejected.append(py::make_tuple(graph.edges[k].from, graph.edges[k].to));
  d["rejected"] = rejected;
  if (s.certify) {
    const Certificate c = certifySeSync(withoutEdges(graph, robust.rejected), r.poses);
    py::dict cert;
    cert["certified"] = c.certified;
    cert["converged"] = c.converged;
    cert["min_eigenvalue"] = c.converged ? py::cast(c.min_eigenvalue) : py::none();
    cert["seconds"] = c.seconds;
    d["certificate"] = cert;
  }
  return d;
}

}  // namespace

void bindPoseGraph(py::module_& m) {
  py::class_<PyPoseGraph>(m, "PoseGraph",
                          "Poses (4 x 4 matrices in 3-D, (x, y, theta) in 2-D) and relative measurements between "
                          "them with their information matrices")
      .def(py::init<int>(), py::arg("dimension") = 3)
      .def_property_readonly("dimension", &PyPoseGraph::dimension)
      .def("add_pose", &PyPoseGraph::addPose, py::arg("id"), py::arg("pose"), "An initial estimate")
      .def("add_edge", &PyPoseGraph::addEdge, py::arg("from_id"), py::arg("to_id"), py::arg("measurement"),
           py::arg("information") = py::none(),
           "The measured X_from^-1 X_to; information order [translation, rotation] (identity when not given)")
      .def("fix", &PyPoseGraph::fix, py::arg("id"), "Holds a pose fixed")
      .def_property_readonly("poses", &PyPoseGraph::poses)
      .def_property_readonly("edges", &PyPoseGraph::edges)
      .def_property_readonly("fixed", &PyPoseGraph::fixed);
  m.def(
      "read_pose_graph",
      [](const std::string& path, bool skip_unknown_tags) {
        G2oReadOptions options;
        options.skip_unknown_tags = skip_unknown_tags;
        return PyPoseGraph(readPoseGraph(path, options).graph);
      },
      py::arg("path"), py::arg("skip_unknown_tags") = false, "Reads a g2o or TORO file");
  m.def(
      "write_g2o",
      [](const std::string& path, const PyPoseGraph& graph, const py::object& poses) {
        PyPoseGraph out = graph;
        if (!poses.is_none()) {
          for (const auto& item : poses.cast<py::dict>()) {
            out.addPose(item.first.cast<std::uint64_t>(), py::reinterpret_borrow<py::object>(item.second));
          }
        }
        std::visit([&](const auto& g) { writeG2o(path, g); }, out.graph());
      },
      py::arg("path"), py::arg("graph"), py::arg("poses") = py::none(),
      "Writes a g2o file atomically, with `poses` (as optimize returns them) in place of the graph's when given");
  m.def(
      "optimize",
      [](const py::object& input, const std::string& objective, const std::string& init, const std::string& solver,
         const std::string& robust, int max_iterations, int threads, bool certify, bool all_edges_suspect,
         double inlier_chi2, bool skip_unknown_tags) {
        const OptimizeSettings s{objective,         init,       solver, robust, max_iterations, threads, certify,
                                 all_edges_suspect, inlier_chi2};
        AnyPoseGraph graph;
        if (py::isinstance<py::str>(input)) {
          G2oReadOptions options;
          options.skip_unknown_tags = skip_unknown_tags;
          graph = readPoseGraph(input.cast<std::string>(), options).graph;
        } else {
          graph = input.cast<const PyPoseGraph&>().graph();
        }
        return std::visit([&](const auto& g) { return optimizeGraph(g, s); }, graph);
      },
      py::arg("graph"), py::arg("objective") = "chi2", py::arg("init") = "chordal", py::arg("solver") = "gn",
      py::arg("robust") = "none", py::arg("max_iterations") = 100, py::arg("threads") = 0, py::arg("certify") = false,
      py::arg("all_edges_suspect") = false, py::arg("inlier_chi2") = 0.0, py::arg("skip_unknown_tags") = false,
      "Optimizes a pose graph (a PoseGraph or the path of a g2o/TORO file) as `strata optimize` does; returns the "
      "poses and the figures of its --json summary as a dict");
}

}  // namespace strata::python
