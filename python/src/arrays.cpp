// numpy <-> C++ conversions with the checks the file readers apply to the same data, so that an array
// is accepted exactly when the equivalent file would be (docs/python.md, "Errors").
#include <cmath>
#include <sstream>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"

#include "bindings.hpp"

namespace swicp::python {

namespace {

std::string shapeText(const py::array& a) {
  std::ostringstream text;
  text << '(';
  for (py::ssize_t d = 0; d < a.ndim(); ++d) text << (d > 0 ? ", " : "") << a.shape(d);
  text << (a.ndim() == 1 ? ",)" : ")");
  return text.str();
}

std::string dtypeName(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

py::array asArray(const py::handle& object, const std::string& what) {
  py::array a = py::array::ensure(object);
  if (!a)
    throw py::type_error(what + ": expected a numpy array, got " + py::str(py::type::of(object)).cast<std::string>());
  return a;
}

/// Float input (float32/float64) as a C-contiguous array of T; no copy when it already is one.
template <typename T>
py::array_t<T, py::array::c_style> floatArray(const py::handle& object, const std::string& what) {
  const py::array a = asArray(object, what);
  if (a.dtype().kind() != 'f') {
    throw py::type_error(what + ": dtype " + dtypeName(a) + " is not a floating-point type (float32 or float64)");
  }
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

void requireShape(const py::array& a, py::ssize_t rows, const std::string& what) {
  if (a.ndim() != 1 || a.shape(0) != rows) {
    throw py::value_error(what + ": expected " + std::to_string(rows) + " values (one per point), got shape " +
                          shapeText(a));
  }
}

void attachLabels(io::Scan& scan, const py::handle& object, const std::string& what) {
  const py::array a = asArray(object, what);
  requireShape(a, static_cast<py::ssize_t>(scan.size()), what);
  if (a.dtype().kind() != 'u' && a.dtype().kind() != 'i') {
    throw py::type_error(what + ": dtype " + dtypeName(a) + " is not an integer type (uint32 or uint16)");
  }
  const auto words = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  const std::int64_t* w = words.data();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (w[i] < 0 || w[i] > 0xFFFFFFFFLL) {
      throw py::value_error(what + ": point " + std::to_string(i) + " has label " + std::to_string(w[i]) +
                            ", not a uint32 label word");
    }
    // As the .label reader: the semantic id is the low 16 bits, the instance id is dropped.
    scan[i].label = semanticId(static_cast<std::uint32_t>(w[i]));
  }
}

void attachProbabilities(io::Scan& scan, const py::handle& object, const std::string& what) {
  const auto p = floatArray<float>(object, what);
  requireShape(p, static_cast<py::ssize_t>(scan.size()), what);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float v = p.data()[i];
    if (!std::isfinite(v) || v < 0.0F || v > 1.0F) {
      throw py::value_error(what + ": point " + std::to_string(i) + " has probability " + std::to_string(v) +
                            ", outside [0, 1]");
    }
    scan[i].probability = v;
  }
}

void attachTimes(io::Scan& scan, const py::handle& object, const std::string& what) {
  const auto t = floatArray<float>(object, what);
  requireShape(t, static_cast<py::ssize_t>(scan.size()), what);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!std::isfinite(t.data()[i]))
      throw py::value_error(what + ": time of point " + std::to_string(i) + " is not finite");
    scan[i].time = t.data()[i];
  }
}

}  // namespace

io::Scan scanFromArrays(const ScanArrays& arrays, const std::string& what) {
  // Odometry names its arguments points/labels/probs/times; register() source, source_labels, ...
  const std::string prefix = what == "points" ? "" : what + "_";
  if (arrays.points.is_none()) throw py::type_error(what + ": a point array is required");
  const auto points = floatArray<float>(arrays.points, what);
  if (points.ndim() != 2 || (points.shape(1) != 3 && points.shape(1) != 4)) {
    throw py::value_error(what + ": expected an N×3 (x y z) or N×4 (x y z intensity) array, got shape " +
                          shapeText(points));
  }
  const auto n = static_cast<std::size_t>(points.shape(0));
  if (n == 0) throw py::value_error(what + ": empty scan (0 points)");
  const auto columns = static_cast<std::size_t>(points.shape(1));
  io::Scan scan;
  scan.resize(n);
  const float* p = points.data();
  for (std::size_t i = 0; i < n; ++i) {
    const float* row = p + i * columns;
    scan[i] = ScanPoint(row[0], row[1], row[2], columns == 4 ? row[3] : 0.0F);
  }
  if (!arrays.labels.is_none()) attachLabels(scan, arrays.labels, prefix + "labels");
  if (!arrays.probs.is_none()) attachProbabilities(scan, arrays.probs, prefix + "probs");
  if (!arrays.times.is_none()) attachTimes(scan, arrays.times, prefix + "times");
  // The readers' rule for non-finite returns: drop them; a scan with none left is an error.
  io::dropNonFinite(scan);
  if (scan.empty()) fail(what, "all " + std::to_string(n) + " points have non-finite coordinates");
  return scan;
}

py::array_t<double> poseToArray(const Eigen::Isometry3d& pose) {
  py::array_t<double> out({4, 4});
  auto view = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) view(r, c) = pose.matrix()(r, c);
  }
  return out;
}

namespace {

/// Rows of 12 (3×4) or 16 (4×4) numbers, row-major, into poses; rejects anything non-finite.
io::Trajectory posesFromRows(const double* data, std::size_t count, std::size_t stride, const std::string& what) {
  io::Trajectory poses(count, Eigen::Isometry3d::Identity());
  for (std::size_t k = 0; k < count; ++k) {
    const double* m = data + k * stride;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        const double v = m[r * 4 + c];
        if (!std::isfinite(v)) {
          throw py::value_error(what + ": pose " + std::to_string(k) + " has a non-finite entry");
        }
        poses[k].matrix()(r, c) = v;
      }
    }
  }
  return poses;
}

py::array_t<double, py::array::c_style> doubleArray(const py::handle& object, const std::string& what) {
  const py::array a = asArray(object, what);
  if (a.dtype().kind() != 'f' && a.dtype().kind() != 'i' && a.dtype().kind() != 'u') {
    throw py::type_error(what + ": dtype " + dtypeName(a) + " is not numeric");
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

}  // namespace

Eigen::Isometry3d poseFromArray(const py::handle& object, const std::string& what) {
  const auto a = doubleArray(object, what);
  if (a.ndim() != 2 || (a.shape(0) != 3 && a.shape(0) != 4) || a.shape(1) != 4) {
    throw py::value_error(what + ": expected a 4×4 or 3×4 pose matrix, got shape " + shapeText(a));
  }
  return posesFromRows(a.data(), 1, 0, what).front();
}

py::array_t<double> trajectoryToArray(const io::Trajectory& poses) {
  py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto view = out.mutable_unchecked<3>();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) view(static_cast<py::ssize_t>(k), r, c) = poses[k].matrix()(r, c);
    }
  }
  return out;
}

io::Trajectory trajectoryFromArray(const py::handle& object, const std::string& what) {
  const auto a = doubleArray(object, what);
  const bool kitti_rows = a.ndim() == 2 && a.shape(1) == 12;
  const bool matrices = a.ndim() == 3 && (a.shape(1) == 3 || a.shape(1) == 4) && a.shape(2) == 4;
  if (!kitti_rows && !matrices) {
    throw py::value_error(what + ": expected N×4×4, N×3×4 or N×12 (KITTI rows) poses, got shape " + shapeText(a));
  }
  const auto stride = static_cast<std::size_t>(kitti_rows ? 12 : a.shape(1) * 4);
  return posesFromRows(a.data(), static_cast<std::size_t>(a.shape(0)), stride, what);
}

}  // namespace swicp::python
