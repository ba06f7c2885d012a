#include "swicp/weighting/weight_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "swicp/weighting/plugin_helpers.hpp"

namespace swicp {
namespace fs = std::filesystem;
using Kind = WeightError::Kind;

namespace {

const std::vector<std::string> kPipelineKeys = {"stages", "plugin_dirs"};
const std::vector<std::string> kHostStageKeys = {"plugin", "combine", "exponent"};
constexpr double kMaxExponent = 16.0;
constexpr std::string_view kStagePrefix = "stage.";

struct Stage {
  std::string name;
  std::string plugin;
  Combine combine = Combine::multiply;
  double exponent = 1.0;
  std::vector<std::pair<std::string, std::string>> params;  // the plugin's own keys, as written
  std::shared_ptr<const PluginLibrary> library;
  PolicyPtr policy;
};

std::string at(const IniDocument& config, std::size_t line) {
  std::string where = config.path().empty() ? std::string("<config>") : config.path().string();
  if (line > 0) where += ":" + std::to_string(line);
  return where + ": ";
}

[[noreturn]] void badParameter(const IniDocument& config, std::size_t line, const std::string& message) {
  throw WeightError(Kind::bad_parameter, at(config, line) + message);
}

std::string suggest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = closestMatch(word, candidates);
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

fs::path configFolder(const IniDocument& config) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(config.path(), ec);
  return ec ? config.path().parent_path() : absolute.parent_path();
}

std::vector<fs::path> configPluginDirs(const IniDocument& config) {
  std::vector<fs::path> dirs;
  const IniSection* pipeline = config.section("pipeline");
  const IniEntry* entry = pipeline != nullptr ? pipeline->find("plugin_dirs") : nullptr;
  if (entry == nullptr) return dirs;
  for (const auto& item : splitList(entry->value)) {
    const fs::path dir(item);
    dirs.push_back(dir.is_absolute() ? dir : configFolder(config) / dir);
  }
  return dirs;
}

void checkPipelineSection(const IniDocument& config, const IniSection& section) {
  for (const auto& entry : section.entries) {
    if (std::find(kPipelineKeys.begin(), kPipelineKeys.end(), entry.key) != kPipelineKeys.end()) continue;
    badParameter(config, entry.line,
                 "unknown key '" + entry.key + "' in [pipeline]" + suggest(entry.key, kPipelineKeys) +
                     "; valid keys: stages, plugin_dirs");
  }
}

Combine parseCombine(const IniDocument& config, const IniEntry& entry) {
  if (entry.value == "multiply") return Combine::multiply;
  if (entry.value == "min") return Combine::min;
  badParameter(config, entry.line, "combine = '" + entry.value + "' is not multiply|min");
}

double parseExponent(const IniDocument& config, const IniEntry& entry) {
  const double exponent = parseFiniteDouble(entry.value, at(config, entry.line) + "exponent");
  if (exponent <= 0 || exponent > kMaxExponent) {
    badParameter(config, entry.line, "exponent = " + entry.value + " is out of range (0, 16]");
  }
  return exponent;
}

Stage readStage(const IniDocument& config, const std::string& name) {
  Stage stage;
  stage.name = name;
  stage.plugin = name;
  const IniSection* section = config.section(std::string(kStagePrefix) + name);
  if (section == nullptr) return stage;
  for (const auto& entry : section->entries) {
    if (entry.key == "plugin") {
      stage.plugin = entry.value;
    } else if (entry.key == "combine") {
      stage.combine = parseCombine(config, entry);
    } else if (entry.key == "exponent") {
      stage.exponent = parseExponent(config, entry);
    } else {
      stage.params.emplace_back(entry.key, entry.value);
    }
  }
  if (stage.plugin.empty()) badParameter(config, section->line, "[stage." + name + "] plugin is empty");
  return stage;
}

/// Every [stage.x] section must be listed in [pipeline] stages: a misspelt stage must not be ignored.
void checkStageSections(const IniDocument& config, const std::vector<std::string>& names) {
  for (const auto& section : config.sections()) {
    if (!section.name.starts_with(kStagePrefix)) continue;
    const std::string name = section.name.substr(kStagePrefix.size());
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    badParameter(config, section.line,
                 "section [" + section.name + "] is not listed in [pipeline] stages" + suggest(name, names));
  }
}

std::vector<std::string> stageNames(const IniDocument& config) {
  const IniSection* pipeline = config.section("pipeline");
  if (pipeline == nullptr) return {};
  checkPipelineSection(config, *pipeline);
  const IniEntry* entry = pipeline->find("stages");
  if (entry == nullptr) return {};
  std::vector<std::string> names = splitList(entry->value);
  std::set<std::string> seen;
  for (const auto& name : names) {
    if (!seen.insert(name).second) badParameter(config, entry->line, "stage '" + name + "' is listed twice");
  }
  return names;
}

void checkOntology(const IniDocument& config, const LabelMap& labels) {
  const IniSection* dataset = config.section("dataset");
  const IniEntry* entry = dataset != nullptr ? dataset->find("ontology") : nullptr;
  if (entry != nullptr && entry->value != labels.ontology()) {
    badParameter(config, entry->line,
                 "config is for ontology '" + entry->value + "' but the data uses '" + labels.ontology() + "'");
  }
}

std::size_t entryLine(const IniDocument& config, const Stage& stage, const std::string& message) {
  const IniSection* section = config.section(std::string(kStagePrefix) + stage.name);
  if (section == nullptr) return 0;
  for (const auto& entry : section->entries) {
    const std::size_t dot = entry.key.find('.');
    const std::string member = dot == std::string::npos ? std::string() : "'" + entry.key.substr(dot + 1) + "'";
    if (message.find("'" + entry.key + "'") != std::string::npos ||
        message.find(" " + entry.key + " = ") != std::string::npos ||
        (!member.empty() && message.find(member) != std::string::npos)) {
      return entry.line;
    }
  }
  return section->line;
}

/// Host-side check against the plugin's published docs, so a plugin that skips validation still
/// cannot receive an unknown or out-of-range key. One entry at a time: each key's range is its own, and
/// the failing entry's line is then known rather than searched for in the message.
void validateAgainstDocs(const IniDocument& config, const Stage& stage) {
  const auto& d = stage.library->descriptor();
  const IniSection* section = config.section(std::string(kStagePrefix) + stage.name);
  for (const auto& [key, value] : stage.params) {
    const swicp_param param{key.c_str(), value.c_str()};
    swicp_create_args args{};
    args.struct_size = sizeof(args);
    args.stage_name = stage.name.c_str();
    args.params = &param;
    args.param_count = 1;
    try {
      const plugin::Params checked(args, d.params, d.param_count);
    } catch (const plugin::PluginError& e) {
      std::string message = e.what();
      const std::string prefix = plugin::kBadParameterPrefix;
      if (message.starts_with(prefix)) message.erase(0, prefix.size());
      const IniEntry* entry = section != nullptr ? section->find(key) : nullptr;
      throw WeightError(Kind::bad_parameter, at(config, entry != nullptr ? entry->line : 0) + message);
    }
  }
}

struct LabelArgs {
  std::vector<std::string> category_names;
  std::vector<swicp_label_info> infos;
  explicit LabelArgs(const LabelMap& labels) {
    for (const auto& info : labels.classes()) category_names.emplace_back(categoryName(info.category));
    for (std::size_t i = 0; i < labels.classes().size(); ++i) {
      const ClassInfo& info = labels.classes()[i];
      infos.push_back({info.id, info.name.c_str(), category_names[i].c_str(), info.moving ? 1U : 0U});
    }
  }
};

void createStage(const IniDocument& config, const LabelMap& labels, const LabelArgs& label_args, Stage& stage) {
  std::vector<swicp_param> params;
  for (const auto& [key, value] : stage.params) params.push_back({key.c_str(), value.c_str()});
  swicp_create_args args{};
  args.struct_size = sizeof(args);
  args.stage_name = stage.name.c_str();
  args.ontology = labels.ontology().c_str();
  args.params = params.data();
  args.param_count = params.size();
  args.labels = label_args.infos.data();
  args.label_count = label_args.infos.size();
  try {
    stage.policy = createPolicy(stage.library, args);
  } catch (const WeightError& e) {
    // The plugin's own parameter checks (unknown class names, ...) are configuration errors.
    const std::string message = e.what();
    const std::size_t prefix = message.find(plugin::kBadParameterPrefix);
    if (prefix == std::string::npos) throw;
    const std::string detail = message.substr(prefix + std::strlen(plugin::kBadParameterPrefix));
    throw WeightError(Kind::bad_parameter, at(config, entryLine(config, stage, detail)) + detail);
  }
}

}  // namespace

struct WeightPipeline::Impl {
  std::vector<Stage> stages;
  std::vector<float> scratch;
  std::vector<int> class_index_by_id;  // semantic id -> index into class names, -1 = unknown
  std::vector<std::string> class_names;
  std::vector<std::uint32_t> class_ids;
  std::vector<Category> class_categories;
  std::vector<double> class_mass;  // last call; last entry = unknown ids
  std::vector<std::size_t> class_count;
  std::size_t sanitized = 0;

  void setLabels(const LabelMap& labels) {
    std::uint32_t max_id = 0;
    for (const auto& info : labels.classes()) max_id = std::max(max_id, semanticId(info.id));
    class_index_by_id.assign(static_cast<std::size_t>(max_id) + 1, -1);
    for (const auto& info : labels.classes()) {
      class_index_by_id[semanticId(info.id)] = static_cast<int>(class_names.size());
      class_names.push_back(info.name);
      class_ids.push_back(info.id);
      class_categories.push_back(info.category);
    }
    class_mass.assign(class_names.size() + 1, 0.0);
    class_count.assign(class_names.size() + 1, 0);
  }

  [[nodiscard]] std::size_t classSlot(std::uint32_t label) const {
    const std::uint32_t id = semanticId(label);
    const int index = id < class_index_by_id.size() ? class_index_by_id[id] : -1;
    return index >= 0 ? static_cast<std::size_t>(index) : class_names.size();
  }

  /// Non-finite or negative plugin outputs become 0 (counted); then the stage's exponent.
  void sanitizeAndRaise(float* values, std::size_t count, double exponent) {
    for (std::size_t i = 0; i < count; ++i) {
      if (!std::isfinite(values[i]) || values[i] < 0.0F) {
        values[i] = 0.0F;
        ++sanitized;
      }
    }
    if (exponent == 1.0) return;
    const auto e = static_cast<float>(exponent);
    for (std::size_t i = 0; i < count; ++i) values[i] = std::pow(values[i], e);
  }

  static void combine(float* weights, const float* values, std::size_t count, Combine mode) {
    if (mode == Combine::multiply) {
      for (std::size_t i = 0; i < count; ++i) weights[i] *= values[i];
    } else {
      for (std::size_t i = 0; i < count; ++i) weights[i] = std::min(weights[i], values[i]);
    }
  }

  bool runStage(std::size_t index, const swicp_weight_batch& batch, float* out, std::string& error) {
    Stage& stage = stages[index];
    char message[SWICP_WEIGHT_ERROR_SIZE] = {0};
    const int status = stage.library->descriptor().compute(stage.policy.get(), &batch, out, message, sizeof(message));
    if (status == SWICP_OK) return true;
    error = "stage '" + stage.name + "' (plugin " + stage.plugin + "): " + (message[0] ? message : "compute failed");
    return false;
  }

  /// Final guard (products can overflow) and the diagnostics masses in one pass.
  void finish(const swicp_weight_batch& batch, float* weights) {
    std::fill(class_mass.begin(), class_mass.end(), 0.0);
    std::fill(class_count.begin(), class_count.end(), 0);
    for (std::size_t i = 0; i < batch.count; ++i) {
      if (!std::isfinite(weights[i]) || weights[i] < 0.0F) {
        weights[i] = 0.0F;
        ++sanitized;
      }
      const std::size_t slot = classSlot(batch.source_label[i]);
      class_mass[slot] += weights[i];
      ++class_count[slot];
    }
  }
};

WeightPipeline::WeightPipeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WeightPipeline::WeightPipeline(WeightPipeline&&) noexcept = default;
WeightPipeline& WeightPipeline::operator=(WeightPipeline&&) noexcept = default;
WeightPipeline::~WeightPipeline() = default;

WeightPipeline WeightPipeline::fromConfig(const IniDocument& config, const LabelMap& labels,
                                          const std::vector<fs::path>& extra_plugin_dirs) {
  checkOntology(config, labels);
  const std::vector<std::string> names = stageNames(config);
  checkStageSections(config, names);
  std::vector<fs::path> first_dirs = configPluginDirs(config);
  first_dirs.insert(first_dirs.end(), extra_plugin_dirs.begin(), extra_plugin_dirs.end());
  const std::vector<fs::path> search_path = pluginSearchPath(first_dirs);

  auto impl = std::make_unique<Impl>();
  impl->setLabels(labels);
  const LabelArgs label_args(labels);
  for (const auto& name : names) {
    Stage stage = readStage(config, name);
    const bool is_path = stage.plugin.find('/') != std::string::npos;
    // A path names one file; relative to the config's folder like plugin_dirs, never to the CWD.
    const std::string target =
        is_path && fs::path(stage.plugin).is_relative() ? (configFolder(config) / stage.plugin).string() : stage.plugin;
    stage.library = PluginLibrary::open(findPlugin(target, search_path), is_path ? "" : stage.plugin);
    validateAgainstDocs(config, stage);
    createStage(config, labels, label_args, stage);
    impl->stages.push_back(std::move(stage));
  }
  return WeightPipeline(std::move(impl));
}

bool WeightPipeline::compute(const swicp_weight_batch& batch, float* weights, std::string& error) {
  Impl& p = *impl_;
  p.sanitized = 0;
  if (batch.count == 0) {
    p.finish(batch, weights);
    return true;
  }
  const bool complete = batch.struct_size >= plugin::kMinimumBatchSize && weights != nullptr && batch.source_xyz &&
                        batch.target_xyz && batch.target_normal && batch.source_label && batch.source_probability &&
                        batch.target_label && batch.target_probability && batch.residual && batch.squared_distance &&
                        batch.target_observations;
  if (!complete) {
    error = "weight pipeline: batch is too small or lacks an array";
    if (weights != nullptr) std::fill(weights, weights + batch.count, 0.0F);
    return false;
  }
  std::fill(weights, weights + batch.count, 1.0F);
  p.scratch.resize(batch.count);
  for (std::size_t s = 0; s < p.stages.size(); ++s) {
    float* out = s == 0 ? weights : p.scratch.data();  // the first stage initialises the weights
    if (!p.runStage(s, batch, out, error)) {
      std::fill(weights, weights + batch.count, 0.0F);
      return false;
    }
    p.sanitizeAndRaise(out, batch.count, p.stages[s].exponent);
    if (s > 0) Impl::combine(weights, out, batch.count, p.stages[s].combine);
  }
  p.finish(batch, weights);
  return true;
}

std::array<double, kCategoryCount> WeightPipeline::lastCategoryMass() const {
  std::array<double, kCategoryCount> mass{};
  const Impl& p = *impl_;
  for (std::size_t c = 0; c < p.class_names.size(); ++c)
    mass[static_cast<std::size_t>(p.class_categories[c])] += p.class_mass[c];
  mass[static_cast<std::size_t>(Category::void_)] += p.class_mass.back();
  return mass;
}

std::vector<ClassMass> WeightPipeline::lastClassMass() const {
  const Impl& p = *impl_;
  std::vector<ClassMass> masses;
  for (std::size_t c = 0; c < p.class_names.size(); ++c) {
    masses.push_back({p.class_ids[c], p.class_names[c], p.class_mass[c], p.class_count[c]});
  }
  masses.push_back({kUnknownClassId, "(unknown)", p.class_mass.back(), p.class_count.back()});
  return masses;
}

std::size_t WeightPipeline::lastSanitizedCount() const { return impl_->sanitized; }

std::vector<std::pair<std::string, double>> WeightPipeline::stateReport() const {
  std::vector<std::pair<std::string, double>> state;
  std::vector<swicp_report_value> values;
  for (const Stage& stage : impl_->stages) {
    const auto report = reportOf(stage.library->descriptor());
    if (report == nullptr) continue;
    // Ask for the count first, then for all of them: no fixed cap on what a plugin may report.
    values.resize(report(stage.policy.get(), nullptr, 0));
    values.resize(std::min(values.size(), report(stage.policy.get(), values.data(), values.size())));
    for (const swicp_report_value& v : values) {
      const std::string_view name(v.name, ::strnlen(v.name, SWICP_REPORT_NAME_SIZE));
      state.emplace_back(stage.name + "." + std::string(name), v.value);
    }
  }
  return state;
}
std::size_t WeightPipeline::stageCount() const { return impl_->stages.size(); }

std::string WeightPipeline::describe() const {
  const Impl& p = *impl_;
  if (p.stages.empty()) return "weights: none (every weight 1)";
  std::ostringstream text;
  text << "weights:";
  for (std::size_t s = 0; s < p.stages.size(); ++s) {
    const Stage& stage = p.stages[s];
    if (s > 0) text << (stage.combine == Combine::min ? " min" : " *");
    text << ' ' << stage.name;
    if (stage.plugin != stage.name) text << '=' << stage.plugin;
    text << '{';
    for (std::size_t i = 0; i < stage.params.size(); ++i) {
      text << (i > 0 ? ", " : "") << stage.params[i].first << '=' << stage.params[i].second;
    }
    text << '}';
    if (stage.exponent != 1.0) text << '^' << stage.exponent;
  }
  text << " [";
  for (std::size_t s = 0; s < p.stages.size(); ++s) {
    const auto& d = p.stages[s].library->descriptor();
    text << (s > 0 ? "; " : "") << d.name << ' ' << d.version << " from " << p.stages[s].library->file().string();
  }
  text << ']';
  return text.str();
}

}  // namespace swicp
