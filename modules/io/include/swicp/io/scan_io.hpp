#pragma once
// Per-scan binary files of the KITTI / SemanticKITTI family and swicp's two sidecars
// (see docs/datasets.md for the exact byte layouts):
//   velodyne/NNNNNN.bin      float32 x, y, z, remission per point (16 bytes a point)
//   labels/NNNNNN.label      uint32 per point: semantic id = low 16 bits, instance id = high 16 bits
//   probs/NNNNNN.bin         float32 per point in [0, 1]: the probability of the predicted label
//   point_times/NNNNNN.bin   float32 per point: seconds since the start of the sweep
// Every reader validates sizes and values and throws swicp::Error naming the file (and byte offset).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"

namespace swicp::io {

using Scan = pcl::PointCloud<swicp::ScanPoint>;

/// What a scan reader saw; points with a non-finite x, y, z or remission are dropped, not returned.
struct ReadStats {
  std::size_t points_in_file = 0;
  std::size_t non_finite_dropped = 0;
};

/// Reads a KITTI .bin scan. Points get label 0 (unlabeled/void), probability 1 and time 0.
/// Non-finite points are dropped and counted in `stats`. Throws on an empty file, a size that is not
/// a multiple of 16 bytes, or a scan in which every point is non-finite.
Scan readKittiBin(const std::filesystem::path& path, ReadStats* stats = nullptr);
/// Like readKittiBin but keeps every record, non-finite ones included, so that per-point sidecars can be
/// attached by index before dropNonFinite() is applied. Use readKittiBin unless you need that.
Scan readKittiBinAllRecords(const std::filesystem::path& path);
/// Removes points with a non-finite x, y, z or intensity; adds the count to stats->non_finite_dropped.
void dropNonFinite(Scan& scan, ReadStats* stats = nullptr);

/// Raw .label words (instance bits kept; use swicp::semanticId for the class). Throws unless the file
/// holds exactly expected_count words.
std::vector<std::uint32_t> readLabels(const std::filesystem::path& path, std::size_t expected_count);
/// Probabilities sidecar; throws unless exactly expected_count values, each finite and in [0, 1].
std::vector<float> readProbabilities(const std::filesystem::path& path, std::size_t expected_count);
/// Per-point time sidecar (seconds since sweep start); throws unless exactly expected_count finite values.
std::vector<float> readPointTimes(const std::filesystem::path& path, std::size_t expected_count);

/// Writes x, y, z, intensity of every point. Throws for an empty or non-finite scan (the reader would
/// reject the file) or when the file cannot be written.
void writeKittiBin(const std::filesystem::path& path, const Scan& scan);
void writeLabels(const std::filesystem::path& path, const std::vector<std::uint32_t>& labels);
/// Throws if a value is non-finite or outside [0, 1].
void writeProbabilities(const std::filesystem::path& path, const std::vector<float>& probabilities);
/// Throws if a value is non-finite.
void writePointTimes(const std::filesystem::path& path, const std::vector<float>& times);

/// Reads a PCD file (any PCL encoding). x, y, z are required; intensity, label, probability and time
/// are used when present (any numeric PCD type), else 0 / 0 / 1 / 0. Non-finite points are dropped and
/// counted; a probability outside [0, 1] or a label that is negative or above 2^32-1 is an error naming the point.
Scan readPcdScan(const std::filesystem::path& path, ReadStats* stats = nullptr);
/// Writes a binary PCD with all ScanPoint fields (x y z intensity label probability time).
void writePcdScan(const std::filesystem::path& path, const Scan& scan);

/// The label words of a scan's points (point.label), for writeLabels.
std::vector<std::uint32_t> labelsOf(const Scan& scan);
std::vector<float> probabilitiesOf(const Scan& scan);
std::vector<float> timesOf(const Scan& scan);

}  // namespace swicp::io
