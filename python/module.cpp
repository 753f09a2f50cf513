// The `strata` Python module: scene graphs and their queries, pose-graph optimization, the simulator and the
// mapper, with numpy arrays for points and poses (docs/python.md).
#include "bindings.h"
#include "strata/graph/linear_algebra_threads.h"

PYBIND11_MODULE(strata, m) {
  m.doc() = "Strata: hierarchical scene-graph SLAM (scene graphs, pose-graph optimization, simulator, mapper)";
  m.attr("__version__") = STRATA_VERSION;
  // As `strata` does: one BLAS/OpenMP thread under CHOLMOD (Ceres' own threads do the parallel work), so that the
  // module's figures are the program's, bit for bit (linear_algebra_threads.h).
  strata::setLinearAlgebraThreads(1);
  strata::python::bindErrors(m);
  strata::python::bindSceneGraph(m);
  strata::python::bindPoseGraph(m);
  strata::python::bindMapping(m);
}
