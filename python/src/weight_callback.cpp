// A Python callable as the ICP weight function: the batch goes to Python as numpy views (no copies),
// the weights come back as one float32 array. Exceptions are kept and re-raised after the registration,
// so they reach the caller of register()/register_frame() instead of being turned into a message.
#include <cmath>
#include <utility>

#include "bindings.hpp"

namespace swicp::python {

namespace {

/// A read-only 1-D or N×3 view of host memory, kept valid only for the duration of the call (`base`
/// stops numpy from taking ownership). An empty or absent array becomes a fresh empty array.
template <typename T>
py::object view(const T* data, std::size_t count, std::size_t columns, const py::capsule& base) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)};
  if (columns > 1) shape.push_back(static_cast<py::ssize_t>(columns));
  if (data == nullptr || count == 0) return py::array_t<T>(shape);
  py::array_t<T> array(shape, data, base);
  array.attr("flags").attr("writeable") = false;
  return array;
}

py::dict batchDict(const swicp_weight_batch& b) {
  const py::capsule base(&b, [](void*) {});  // the host owns the memory; nothing to free
  py::dict d;
  d["iteration"] = b.iteration;
  d["frame"] = b.frame;
  d["count"] = b.count;
  d["source_xyz"] = view(b.source_xyz, b.count, 3, base);
  d["target_xyz"] = view(b.target_xyz, b.count, 3, base);
  d["target_normal"] = view(b.target_normal, b.count, 3, base);
  d["source_label"] = view(b.source_label, b.count, 1, base);
  d["source_probability"] = view(b.source_probability, b.count, 1, base);
  d["target_label"] = view(b.target_label, b.count, 1, base);
  d["target_probability"] = view(b.target_probability, b.count, 1, base);
  d["residual"] = view(b.residual, b.count, 1, base);
  d["squared_distance"] = view(b.squared_distance, b.count, 1, base);
  d["target_observations"] = view(b.target_observations, b.count, 1, base);
  d["target_planarity"] = b.target_planarity != nullptr ? view(b.target_planarity, b.count, 1, base) : py::none();
  return d;
}

void copyWeights(const py::object& result, std::size_t count, float* weights) {
  const auto w = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(result);
  if (!w) throw py::type_error("weight function: must return a numeric array of weights");
  if (w.ndim() != 1 || static_cast<std::size_t>(w.shape(0)) != count) {
    throw py::value_error("weight function: returned " + std::to_string(w.size()) + " weights in " +
                          std::to_string(w.ndim()) + " dimension(s) for " + std::to_string(count) +
                          " correspondences (need a 1-D array of that length)");
  }
  for (std::size_t i = 0; i < count; ++i) {
    const float v = w.data()[i];
    if (!std::isfinite(v) || v < 0.0F) {
      throw py::value_error("weight function: weight " + std::to_string(i) + " is " + std::to_string(v) +
                            " (weights must be finite and >= 0)");
    }
    weights[i] = v;
  }
}

}  // namespace

PythonWeightFunction::PythonWeightFunction(py::object callable) : callable_(std::move(callable)) {
  if (!PyCallable_Check(callable_.ptr())) throw py::type_error("weights: expected a callable (batch dict -> weights)");
}

SemanticICP<ScanPoint>::WeightFunction PythonWeightFunction::function() {
  return [this](const swicp_weight_batch& batch, float* weights, std::string& error) {
    return compute(batch, weights, error);
  };
}

bool PythonWeightFunction::compute(const swicp_weight_batch& batch, float* weights, std::string& error) {
  py::gil_scoped_acquire gil;  // the registration runs with the GIL released
  if (pending_) {              // a later ICP attempt of the same frame: fail it the same way, call Python no more
    error = "Python weight function raised an exception";
    return false;
  }
  try {
    copyWeights(callable_(batchDict(batch)), batch.count, weights);
    return true;
  } catch (const std::exception& e) {  // error_already_set (the callable raised) or our own checks
    pending_ = std::current_exception();
    error = std::string("Python weight function: ") + e.what();
    return false;
  }
}

void PythonWeightFunction::rethrow() {
  if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
}

}  // namespace swicp::python
