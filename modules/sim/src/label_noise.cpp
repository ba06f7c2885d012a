#include "swicp/sim/label_noise.hpp"

#include <algorithm>
#include <cmath>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/core/paths.hpp"
#include "swicp/sim/random.hpp"

namespace swicp::sim {

namespace {

const std::vector<std::string> kModelKeys = {"ontology",         "blob_size",    "blob_fraction", "persistence",
                                             "confident_margin", "wrong_margin", "margin_sigma",  "margin_per_m"};

const ClassInfo& classNamed(const LabelMap& labels, const std::string& name, const std::filesystem::path& file,
                            std::size_t line) {
  const ClassInfo* info = labels.byName(name);
  if (info == nullptr) {
    const std::string hint = labels.closestClassName(name);
    failAtLine(file, line,
               "unknown " + labels.ontology() + " class '" + name + "'" +
                   (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"));
  }
  return *info;
}

double probability(double p, const std::string& key, const std::filesystem::path& file, std::size_t line) {
  if (p < 0.0 || p > 1.0) failAtLine(file, line, key + " must be in [0, 1]");
  return p;
}

}  // namespace

std::filesystem::path ConfusionModel::defaultConfig(const std::string& ontology) {
  return findConfigFile(std::filesystem::path("sim") / ("confusion_" + ontology + ".ini"));
}

ConfusionModel ConfusionModel::load(const std::filesystem::path& file, const LabelMap& labels) {
  const IniDocument doc = IniDocument::load(file);
  ConfusionModel model;
  for (const auto& section : doc.sections()) {
    if (section.name.empty() && section.entries.empty()) continue;  // comments before the first header
    if (section.name == "model") {
      for (const auto& e : section.entries) {
        if (std::find(kModelKeys.begin(), kModelKeys.end(), e.key) == kModelKeys.end())
          failAtLine(file, e.line, "unknown key '" + e.key + "' in [model]");
        const std::string where = file.string() + ":" + std::to_string(e.line) + ": " + e.key;
        if (e.key == "ontology") {
          if (e.value != labels.ontology())
            failAtLine(file, e.line,
                       "ontology '" + e.value + "' does not match the scenario's '" + labels.ontology() + "'");
          continue;
        }
        if (e.key == "persistence") {
          model.persistence = static_cast<int>(parseInteger(e.value, where));
          if (model.persistence < 1) failAtLine(file, e.line, "persistence must be >= 1");
          continue;
        }
        const double v = parseFiniteDouble(e.value, where);
        if (e.key == "blob_size")
          model.blob_size = v;
        else if (e.key == "blob_fraction")
          model.blob_fraction = probability(v, e.key, file, e.line);
        else if (e.key == "confident_margin")
          model.confident_margin = v;
        else if (e.key == "wrong_margin")
          model.wrong_margin = v;
        else if (e.key == "margin_sigma")
          model.margin_sigma = v;
        else if (e.key == "margin_per_m")
          model.margin_per_m = v;
        if (e.key == "blob_size" && v <= 0.0) failAtLine(file, e.line, "blob_size must be > 0");
      }
      continue;
    }
    const std::string prefix = "confusion.";
    if (section.name.rfind(prefix, 0) != 0) failAtLine(file, section.line, "unknown section [" + section.name + "]");
    const ClassInfo& from = classNamed(labels, section.name.substr(prefix.size()), file, section.line);
    ConfusionRow row;
    for (const auto& e : section.entries) {
      const ClassInfo& to = classNamed(labels, e.key, file, e.line);
      if (to.id == from.id) failAtLine(file, e.line, "a class cannot be confused with itself");
      const double p =
          probability(parseFiniteDouble(e.value, file.string() + ":" + std::to_string(e.line)), e.key, file, e.line);
      row.targets.emplace_back(static_cast<std::uint16_t>(to.id), p);
      row.total += p;
    }
    if (row.total > 1.0)
      failAtLine(file, section.line, "confusion probabilities of '" + from.name + "' sum to more than 1");
    model.rows_[static_cast<std::uint16_t>(from.id)] = row;
  }
  return model;
}

double ConfusionModel::errorRate(std::uint16_t id) const {
  const auto it = rows_.find(id);
  return it == rows_.end() ? 0.0 : it->second.total;
}

void ConfusionModel::apply(SimulatedScan& scan, std::size_t frame, std::uint64_t seed) const {
  const double softmax_rest = 2.0;  // mass of the other classes at logit 0 (about three plausible classes)
  Rng rng(hashCombine(seed, 0x1AB, frame));
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    auto& p = scan.cloud[i];
    if (!scan.returned.empty() && scan.returned[i] == 0) continue;
    const auto cls = static_cast<std::uint16_t>(semanticId(p.label));
    const std::uint32_t instance = p.label >> 16U;
    // Blob identity: a whole object for things, a world-fixed cell for stuff; it keeps its decision for
    // `persistence` frames (staggered per blob) before redrawing, like a network's flickering mistakes.
    const Eigen::Vector3f& w = scan.world[i];
    std::uint64_t key = 0;
    if (instance != 0) {
      key = hashCombine(instance, cls);
    } else {
      const double off = 0.37 * static_cast<double>(cls % 7);
      key = hashCombine(latticeHash(static_cast<std::int64_t>(std::floor(w.x() / blob_size + off)),
                                    static_cast<std::int64_t>(std::floor(w.y() / blob_size + off)), cls),
                        static_cast<std::uint64_t>(std::floor(w.z() / blob_size + off)));
    }
    const std::uint64_t stagger = mix64(key) % static_cast<std::uint64_t>(persistence);
    const std::uint64_t epoch = (frame + stagger) / static_cast<std::uint64_t>(persistence);
    const std::uint64_t blob = hashCombine(seed, key, epoch);
    const double u = rng.uniform() < blob_fraction ? unitFromHash(blob) : rng.uniform();
    std::uint16_t predicted = cls;
    const auto it = rows_.find(cls);
    if (it != rows_.end() && u < it->second.total) {
      double acc = 0.0;
      for (const auto& [to, prob] : it->second.targets) {
        acc += prob;
        if (u < acc) {
          predicted = to;
          break;
        }
      }
    }
    const double range = p.getVector3fMap().norm();
    const double blob_conf = 0.5 * (2.0 * unitFromHash(mix64(blob ^ 0xC0)) - 1.0);
    const bool wrong = predicted != cls;
    const double mean = wrong ? wrong_margin : confident_margin - margin_per_m * range + blob_conf;
    const double margin = std::max(-1.0, rng.normal(mean, margin_sigma));
    const double prob = std::exp(margin) / (std::exp(margin) + softmax_rest);
    p.label = static_cast<std::uint32_t>(predicted) | (instance << 16U);
    p.probability = static_cast<float>(std::clamp(prob, 0.05, 0.999));
  }
}

}  // namespace swicp::sim
