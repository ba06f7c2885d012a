// PCD scans. Conversion from the PCL blob is done by hand rather than with pcl::fromPCLPointCloud2 so
// that any numeric field type is accepted (label is often stored as int or float) and so that fields a
// file lacks get our documented defaults silently instead of a PCL console warning per file.
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "swicp/core/error.hpp"
#include "swicp/io/scan_io.hpp"

namespace swicp::io {
namespace {

template <typename T>
double load(const std::uint8_t* ptr) {
  T value;
  std::memcpy(&value, ptr, sizeof(T));
  return static_cast<double>(value);
}

double fieldValue(std::uint8_t datatype, const std::uint8_t* ptr) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      return load<std::int8_t>(ptr);
    case pcl::PCLPointField::UINT8:
      return load<std::uint8_t>(ptr);
    case pcl::PCLPointField::INT16:
      return load<std::int16_t>(ptr);
    case pcl::PCLPointField::UINT16:
      return load<std::uint16_t>(ptr);
    case pcl::PCLPointField::INT32:
      return load<std::int32_t>(ptr);
    case pcl::PCLPointField::UINT32:
      return load<std::uint32_t>(ptr);
    case pcl::PCLPointField::FLOAT32:
      return load<float>(ptr);
    case pcl::PCLPointField::FLOAT64:
      return load<double>(ptr);
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

std::size_t fieldBytes(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 4;
  }
}

/// PCL prints its own multi-line diagnostics for bad files; ours is the one-line Error, so PCL is muted
/// while reading (restored afterwards).
class QuietPcl {
 public:
  QuietPcl() : saved_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(saved_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL saved_;
};

void requireSaneHeader(pcl::PCDReader& reader, const std::filesystem::path& path) {
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_index = 0;
  if (reader.readHeader(path.string(), header, origin, orientation, version, data_type, data_index) < 0) {
    fail(path, "not a readable PCD file (bad header)");
  }
  if (header.fields.empty()) fail(path, "not a readable PCD file (no FIELDS)");
  if (static_cast<std::size_t>(header.width) * header.height == 0) fail(path, "PCD file has no points");
}

/// Never trust a header: every field must lie inside a point and every point inside the data.
void requireConsistentLayout(const pcl::PCLPointCloud2& blob, const std::filesystem::path& path) {
  for (const auto& field : blob.fields) {
    if (static_cast<std::size_t>(field.offset) + fieldBytes(field.datatype) > blob.point_step) {
      fail(path, "field '" + field.name + "' lies outside the point record");
    }
  }
  const std::size_t row_bytes = static_cast<std::size_t>(blob.width) * blob.point_step;
  if (blob.row_step < row_bytes || static_cast<std::size_t>(blob.row_step) * blob.height > blob.data.size()) {
    fail(path, "point data is shorter than the header's WIDTH x HEIGHT");
  }
}

std::optional<pcl::PCLPointField> findField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& field : blob.fields) {
    if (field.name == name) return field;
  }
  return std::nullopt;
}

/// Reads one field of every point; nothing when the file has no such field.
std::optional<std::vector<double>> column(const pcl::PCLPointCloud2& blob, const std::string& name,
                                          const std::filesystem::path& path) {
  const auto field = findField(blob, name);
  if (!field) return std::nullopt;
  if (field->datatype < pcl::PCLPointField::INT8 || field->datatype > pcl::PCLPointField::FLOAT64) {
    fail(path, "field '" + name + "' has an unsupported data type");
  }
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(blob.width) * blob.height);
  for (std::uint32_t r = 0; r < blob.height; ++r) {
    for (std::uint32_t c = 0; c < blob.width; ++c) {
      const std::size_t offset =
          static_cast<std::size_t>(r) * blob.row_step + static_cast<std::size_t>(c) * blob.point_step + field->offset;
      values.push_back(fieldValue(field->datatype, blob.data.data() + offset));
    }
  }
  return values;
}

std::vector<double> requiredColumn(const pcl::PCLPointCloud2& blob, const std::string& name,
                                   const std::filesystem::path& path) {
  auto values = column(blob, name, path);
  if (!values) fail(path, "PCD file has no '" + name + "' field");
  return *values;
}

std::uint32_t labelValue(double value, std::size_t index, const std::filesystem::path& path) {
  if (!std::isfinite(value) || value < 0.0 || value > 4294967295.0 || value != std::floor(value)) {
    fail(path,
         "point " + std::to_string(index) + " has label " + std::to_string(value) + ", not an integer in [0, 2^32-1]");
  }
  return static_cast<std::uint32_t>(value);
}

float probabilityValue(double value, std::size_t index, const std::filesystem::path& path) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    fail(path, "point " + std::to_string(index) + " has probability " + std::to_string(value) + ", outside [0, 1]");
  }
  return static_cast<float>(value);
}

}  // namespace

Scan readPcdScan(const std::filesystem::path& path, ReadStats* stats) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "no such file");
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  int status = -1;
  try {
    const QuietPcl quiet;
    requireSaneHeader(reader, path);  // PCL 1.13's read() crashes on a header without FIELDS
    status = reader.read(path.string(), blob);
  } catch (const std::exception& e) {
    fail(path, std::string("not a readable PCD file: ") + e.what());
  }
  if (status < 0) fail(path, "not a readable PCD file");
  const std::size_t count = static_cast<std::size_t>(blob.width) * blob.height;
  if (count == 0) fail(path, "PCD file has no points");
  requireConsistentLayout(blob, path);
  const auto x = requiredColumn(blob, "x", path);
  const auto y = requiredColumn(blob, "y", path);
  const auto z = requiredColumn(blob, "z", path);
  const auto intensity = column(blob, "intensity", path);
  const auto label = column(blob, "label", path);
  const auto probability = column(blob, "probability", path);
  const auto time = column(blob, "time", path);

  Scan scan;
  scan.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    ScanPoint& p = scan[i];
    p.x = static_cast<float>(x[i]);
    p.y = static_cast<float>(y[i]);
    p.z = static_cast<float>(z[i]);
    if (intensity) p.intensity = static_cast<float>((*intensity)[i]);
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity);
    if (!finite) continue;  // dropped below; its other fields do not matter
    if (label) p.label = labelValue((*label)[i], i, path);
    if (probability) p.probability = probabilityValue((*probability)[i], i, path);
    if (time) {
      if (!std::isfinite((*time)[i])) fail(path, "point " + std::to_string(i) + " has a non-finite time");
      p.time = static_cast<float>((*time)[i]);
    }
  }
  ReadStats local;
  local.points_in_file = count;
  dropNonFinite(scan, &local);
  if (scan.empty()) fail(path, "all " + std::to_string(count) + " points have non-finite coordinates");
  if (stats != nullptr) *stats = local;
  return scan;
}

void writePcdScan(const std::filesystem::path& path, const Scan& scan) {
  if (scan.empty()) fail(path, "refusing to write an empty scan");
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  if (pcl::io::savePCDFileBinary(path.string(), scan) != 0) fail(path, "cannot write PCD file");
}

}  // namespace swicp::io
