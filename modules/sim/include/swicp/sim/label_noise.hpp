#pragma once
// "Predicted" labels like a segmentation network's: a per-class confusion table read from a config file,
// errors that are spatially coherent (whole objects and metre-sized blobs of a surface flip together and
// stay flipped for a few frames), and softmax-like probabilities that are lower where the label is wrong.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "swicp/core/label_map.hpp"
#include "swicp/sim/scanner.hpp"

namespace swicp::sim {

struct ConfusionRow {
  std::vector<std::pair<std::uint16_t, double>> targets;  // wrong class id, probability
  double total = 0.0;
};

class ConfusionModel {
 public:
  /// Reads [model] and [confusion.<class>] sections; class names per `labels`. Throws Error "file:line: ..."
  static ConfusionModel load(const std::filesystem::path& file, const LabelMap& labels);
  /// configs/sim/confusion_<ontology>.ini from the config search path.
  static std::filesystem::path defaultConfig(const std::string& ontology);

  /// Replaces ground-truth labels (and probabilities) of `scan` with predictions for frame `frame`.
  void apply(SimulatedScan& scan, std::size_t frame, std::uint64_t seed) const;
  /// Configured probability that a point of class `id` is mislabelled.
  [[nodiscard]] double errorRate(std::uint16_t id) const;

  double blob_size = 1.5;
  double blob_fraction = 0.7;
  int persistence = 5;
  double confident_margin = 3.2;
  double wrong_margin = 0.5;
  double margin_sigma = 0.8;
  double margin_per_m = 0.02;

 private:
  std::map<std::uint16_t, ConfusionRow> rows_;
};

}  // namespace swicp::sim
