// The parts of the `strata` Python module (pybind11), one per area; module.cpp puts them together.
#pragma once

#include <pybind11/pybind11.h>

namespace strata::python {

void bindErrors(pybind11::module_& m);
void bindSceneGraph(pybind11::module_& m);  // Key, Layer, SceneGraph and its queries, loading and saving
void bindPoseGraph(pybind11::module_& m);   // PoseGraph, g2o/TORO files, optimize
void bindMapping(pybind11::module_& m);     // simulate, run, Mapper

}  // namespace strata::python
