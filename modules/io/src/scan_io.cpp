#include "swicp/io/scan_io.hpp"

#include <array>
#include <cmath>

#include "binary_file.hpp"
#include "swicp/core/error.hpp"

namespace swicp::io {
namespace {

constexpr std::size_t kBinRecordBytes = 4 * sizeof(float);

bool isFinitePoint(const ScanPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity);
}

void finishCloud(Scan& scan) {
  scan.width = static_cast<std::uint32_t>(scan.size());
  scan.height = 1;
  scan.is_dense = true;
  for (const auto& p : scan) {
    if (!isFinitePoint(p)) {
      scan.is_dense = false;
      break;
    }
  }
}

template <typename T>
void writeValues(const std::filesystem::path& path, const std::vector<T>& values) {
  detail::writeBytes(path, values.data(), values.size() * sizeof(T));
}

}  // namespace

Scan readKittiBinAllRecords(const std::filesystem::path& path) {
  const std::vector<char> bytes = detail::readBytes(path);
  if (bytes.empty()) fail(path, "empty scan file (0 bytes)");
  if (bytes.size() % kBinRecordBytes != 0) {
    fail(path, "size " + std::to_string(bytes.size()) +
                   " bytes is not a multiple of 16 (x, y, z, remission float32 per point): truncated file?");
  }
  const std::size_t count = bytes.size() / kBinRecordBytes;
  const std::vector<float> values = detail::valuesFromBytes<float>(bytes, 4 * count);
  Scan scan;
  scan.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    ScanPoint& p = scan[i];
    p.x = values[4 * i];
    p.y = values[4 * i + 1];
    p.z = values[4 * i + 2];
    p.intensity = values[4 * i + 3];
  }
  finishCloud(scan);
  return scan;
}

void dropNonFinite(Scan& scan, ReadStats* stats) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (isFinitePoint(scan[i])) scan[kept++] = scan[i];
  }
  const std::size_t dropped = scan.size() - kept;
  scan.resize(kept);
  finishCloud(scan);
  if (stats != nullptr) stats->non_finite_dropped += dropped;
}

Scan readKittiBin(const std::filesystem::path& path, ReadStats* stats) {
  Scan scan = readKittiBinAllRecords(path);
  ReadStats local;
  local.points_in_file = scan.size();
  dropNonFinite(scan, &local);
  if (scan.empty()) fail(path, "all " + std::to_string(local.points_in_file) + " points have non-finite coordinates");
  if (stats != nullptr) *stats = local;
  return scan;
}

std::vector<std::uint32_t> readLabels(const std::filesystem::path& path, std::size_t expected_count) {
  const std::vector<char> bytes = detail::readBytes(path);
  detail::requireCount(path, bytes.size(), sizeof(std::uint32_t), expected_count, "labels");
  return detail::valuesFromBytes<std::uint32_t>(bytes, expected_count);
}

std::vector<float> readProbabilities(const std::filesystem::path& path, std::size_t expected_count) {
  const std::vector<char> bytes = detail::readBytes(path);
  detail::requireCount(path, bytes.size(), sizeof(float), expected_count, "probabilities");
  std::vector<float> values = detail::valuesFromBytes<float>(bytes, expected_count);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || values[i] < 0.0F || values[i] > 1.0F) {
      failAtByte(path, i * sizeof(float),
                 "probability of point " + std::to_string(i) + " is " + std::to_string(values[i]) + ", outside [0, 1]");
    }
  }
  return values;
}

std::vector<float> readPointTimes(const std::filesystem::path& path, std::size_t expected_count) {
  const std::vector<char> bytes = detail::readBytes(path);
  detail::requireCount(path, bytes.size(), sizeof(float), expected_count, "point times");
  std::vector<float> values = detail::valuesFromBytes<float>(bytes, expected_count);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      failAtByte(path, i * sizeof(float), "time of point " + std::to_string(i) + " is not finite");
    }
  }
  return values;
}

void writeKittiBin(const std::filesystem::path& path, const Scan& scan) {
  if (scan.empty()) fail(path, "refusing to write an empty scan (readers reject empty .bin files)");
  std::vector<float> values;
  values.reserve(4 * scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const ScanPoint& p = scan[i];
    if (!isFinitePoint(p)) fail(path, "refusing to write point " + std::to_string(i) + ": non-finite value");
    values.insert(values.end(), {p.x, p.y, p.z, p.intensity});
  }
  writeValues(path, values);
}

void writeLabels(const std::filesystem::path& path, const std::vector<std::uint32_t>& labels) {
  writeValues(path, labels);
}

void writeProbabilities(const std::filesystem::path& path, const std::vector<float>& probabilities) {
  for (std::size_t i = 0; i < probabilities.size(); ++i) {
    const float v = probabilities[i];
    if (!std::isfinite(v) || v < 0.0F || v > 1.0F) {
      fail(path, "refusing to write probability " + std::to_string(v) + " of point " + std::to_string(i) +
                     ": outside [0, 1]");
    }
  }
  writeValues(path, probabilities);
}

void writePointTimes(const std::filesystem::path& path, const std::vector<float>& times) {
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) fail(path, "refusing to write non-finite time of point " + std::to_string(i));
  }
  writeValues(path, times);
}

std::vector<std::uint32_t> labelsOf(const Scan& scan) {
  std::vector<std::uint32_t> out;
  out.reserve(scan.size());
  for (const auto& p : scan) out.push_back(p.label);
  return out;
}

std::vector<float> probabilitiesOf(const Scan& scan) {
  std::vector<float> out;
  out.reserve(scan.size());
  for (const auto& p : scan) out.push_back(p.probability);
  return out;
}

std::vector<float> timesOf(const Scan& scan) {
  std::vector<float> out;
  out.reserve(scan.size());
  for (const auto& p : scan) out.push_back(p.time);
  return out;
}

}  // namespace swicp::io
