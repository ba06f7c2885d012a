#pragma once
// A LiDAR sequence folder, auto-detected (docs/datasets.md has the full rules):
//   kitti   velodyne/NNNNNN.bin [+ labels/NNNNNN.label, probs/NNNNNN.bin, point_times/NNNNNN.bin]
//   rellis  os1_cloud_node_kitti_bin/NNNNNN.bin [+ os1_cloud_node_semantickitti_label_id/NNNNNN.label, probs/,
//   point_times/] pcd     NNNNNN.pcd files in the folder itself, optional fields intensity, label, probability, time
// plus optional poses.txt (KITTI format; camera frame when calib.txt has Tr), calib.txt and times.txt.
// Frame numbers come from the trailing digits of the file names and must be consecutive.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "swicp/io/poses.hpp"
#include "swicp/io/scan_io.hpp"

namespace swicp::io {

enum class Layout { kitti, rellis, pcd };
std::string layoutName(Layout layout);

struct SequenceOptions {
  /// Overrides the detected ontology ("semantickitti" | "rellis3d"), e.g. from `[dataset] ontology`.
  std::optional<std::string> ontology;
};

class Sequence {
 public:
  /// Scans the folder and validates its structure (not the scan contents: readScan does that).
  /// Throws swicp::Error naming the folder or the offending file.
  static Sequence open(const std::filesystem::path& dir, const SequenceOptions& options = {});

  [[nodiscard]] Layout layout() const { return layout_; }
  [[nodiscard]] std::size_t size() const { return frames_.size(); }
  /// The scan file's stem, e.g. "000104".
  [[nodiscard]] std::string frameName(std::size_t i) const;
  /// The frame number parsed from the file name (the first frame need not be 0).
  [[nodiscard]] std::uint64_t frameNumber(std::size_t i) const;
  [[nodiscard]] const std::filesystem::path& scanPath(std::size_t i) const;
  /// The scan with labels (semantic id, low 16 bits), probabilities and point times attached when the
  /// sidecars exist; otherwise label 0, probability 1, time 0. Non-finite points are dropped and counted.
  [[nodiscard]] Scan readScan(std::size_t i, ReadStats* stats = nullptr) const;

  [[nodiscard]] bool hasLabels() const { return has_labels_; }
  [[nodiscard]] bool hasProbabilities() const { return has_probabilities_; }
  [[nodiscard]] bool hasPointTimes() const { return has_point_times_; }
  /// poses.txt, one pose per frame of this folder, as written (camera frame when calib has Tr).
  [[nodiscard]] const std::optional<Trajectory>& groundTruth() const { return ground_truth_; }
  [[nodiscard]] const std::optional<Eigen::Isometry3d>& calibTr() const { return calib_tr_; }
  /// times.txt, one timestamp per frame; empty when the folder has none.
  [[nodiscard]] const std::vector<double>& times() const { return times_; }
  /// "semantickitti" or "rellis3d" (see SequenceOptions and docs/datasets.md for the detection rule).
  [[nodiscard]] std::string ontology() const { return ontology_; }
  [[nodiscard]] const std::filesystem::path& directory() const { return dir_; }

 private:
  struct Frame {
    std::uint64_t number = 0;
    std::filesystem::path scan;
    std::filesystem::path labels;  // empty when absent
    std::filesystem::path probabilities;
    std::filesystem::path point_times;
  };

  void findFrames(const std::filesystem::path& scan_dir, const std::string& extension);
  void attachSidecars(const std::filesystem::path& label_dir);
  void loadTextFiles();

  std::filesystem::path dir_;
  Layout layout_ = Layout::kitti;
  std::string ontology_ = "semantickitti";
  std::vector<Frame> frames_;
  bool has_labels_ = false;
  bool has_probabilities_ = false;
  bool has_point_times_ = false;
  std::optional<Trajectory> ground_truth_;
  std::optional<Eigen::Isometry3d> calib_tr_;
  std::vector<double> times_;
};

}  // namespace swicp::io
