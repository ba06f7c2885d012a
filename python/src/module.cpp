// The extension module swicp._swicp; the package's __init__.py re-exports it (docs/python.md).
#include "bindings.hpp"

PYBIND11_MODULE(_swicp, m) {
  m.doc() = "swicp: semantic-weighted ICP LiDAR odometry (C++ core; see docs/python.md)";
  swicp::python::bindErrors(m);  // first: the other bindings' docstrings and signatures mention swicp.Error
  swicp::python::bindOdometry(m);
  swicp::python::bindRegistration(m);
  swicp::python::bindDatasets(m);
  swicp::python::bindMetrics(m);
  swicp::python::bindSim(m);
  swicp::python::bindPseudoClasses(m);
}
