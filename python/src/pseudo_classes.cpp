// swicp.pseudo_classes: the odometry's geometric classifier (pseudo_classes.hpp) on a numpy cloud, so
// its accuracy can be measured against labelled data (scripts/pseudo_class_accuracy.py).
#include "swicp/core/label_map.hpp"
#include "swicp/odometry/pseudo_classes.hpp"

#include "bindings.hpp"

namespace swicp::python {

namespace {

py::tuple pseudoClasses(const py::object& points, double spacing, const std::string& ontology) {
  if (!(spacing > 0.0)) throw py::value_error("spacing must be > 0 (m), got " + std::to_string(spacing));
  const py::array given_array = py::array::ensure(points);
  const py::ssize_t given = given_array ? given_array.shape(0) : 0;
  io::Scan scan = scanFromArrays(ScanArrays{points, py::none(), py::none(), py::none()}, "points");
  if (static_cast<py::ssize_t>(scan.size()) != given) {
    throw py::value_error("points: every point must be finite (one label per input row is returned)");
  }
  const odometry::PseudoClassifier classifier(LabelMap::builtin(ontology));
  {
    py::gil_scoped_release release;
    classifier.classify(scan, spacing);
  }
  const auto n = static_cast<py::ssize_t>(scan.size());
  py::array_t<std::uint32_t> labels(n);
  py::array_t<float> probs(n);
  auto l = labels.mutable_unchecked<1>();
  auto p = probs.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    l(i) = scan[static_cast<std::size_t>(i)].label;
    p(i) = scan[static_cast<std::size_t>(i)].probability;
  }
  return py::make_tuple(labels, probs);
}

}  // namespace

void bindPseudoClasses(py::module_& m) {
  m.def("pseudo_classes", &pseudoClasses, py::arg("points"), py::arg("spacing"), py::arg("ontology") = "semantickitti",
        "Geometric pseudo-classes of an N×3 cloud (sensor frame, z up) subsampled at `spacing` m: "
        "(N uint32 labels of the ontology, N float32 probabilities). What odometry.pseudo_classes does.");
}

}  // namespace swicp::python
