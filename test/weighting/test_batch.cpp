#include "test_batch.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <map>

#include "swicp/core/paths.hpp"
#include "swicp/weighting/weight_error.hpp"

namespace swicp::test {

BatchData::BatchData(const std::vector<Correspondence>& items) {
  for (const auto& item : items) add(item);
}

void BatchData::add(const Correspondence& c) {
  const float x = static_cast<float>(size());
  source_xyz_.insert(source_xyz_.end(), {x, 0.0F, c.residual});
  target_xyz_.insert(target_xyz_.end(), {x, 0.0F, 0.0F});
  normal_.insert(normal_.end(), c.normal.begin(), c.normal.end());
  source_label_.push_back(c.scan_label);
  source_probability_.push_back(c.scan_probability);
  target_label_.push_back(c.map_label);
  target_probability_.push_back(c.map_probability);
  residual_.push_back(c.residual);
  squared_distance_.push_back(c.residual * c.residual);
  observations_.push_back(c.observations);
  planarity_.push_back(c.planarity);
}

swicp_weight_batch BatchData::view() const {
  swicp_weight_batch batch{};
  batch.struct_size = sizeof(batch);
  batch.count = size();
  batch.frame = frame_;
  batch.iteration = iteration_;
  batch.source_xyz = source_xyz_.data();
  batch.target_xyz = target_xyz_.data();
  batch.target_normal = normal_.data();
  batch.source_label = source_label_.data();
  batch.source_probability = source_probability_.data();
  batch.target_label = target_label_.data();
  batch.target_probability = target_probability_.data();
  batch.residual = residual_.data();
  batch.squared_distance = squared_distance_.data();
  batch.target_observations = observations_.data();
  batch.target_planarity = without_planarity_ ? nullptr : planarity_.data();
  return batch;
}

namespace {

struct LabelArgs {
  std::vector<std::string> categories;
  std::vector<swicp_label_info> infos;
  explicit LabelArgs(const LabelMap& map) {
    for (const auto& c : map.classes()) categories.emplace_back(categoryName(c.category));
    for (std::size_t i = 0; i < map.classes().size(); ++i) {
      const auto& c = map.classes()[i];
      infos.push_back({c.id, c.name.c_str(), categories[i].c_str(), c.moving ? 1U : 0U});
    }
  }
};

PolicyPtr makePolicy(const std::shared_ptr<PluginLibrary>& library,
                     const std::vector<std::pair<std::string, std::string>>& params, const std::string& ontology) {
  const LabelArgs label_args(labels(ontology));
  std::vector<swicp_param> raw;
  for (const auto& [k, v] : params) raw.push_back({k.c_str(), v.c_str()});
  swicp_create_args args{};
  args.struct_size = sizeof(args);
  args.stage_name = "test";
  args.ontology = ontology.c_str();
  args.params = raw.data();
  args.param_count = raw.size();
  args.labels = label_args.infos.data();
  args.label_count = label_args.infos.size();
  return createPolicy(library, args);
}

std::shared_ptr<PluginLibrary> openPlugin(const std::string& plugin) {
  return PluginLibrary::open(findPlugin(plugin, {builtinPluginDir(), testPluginDir()}), plugin);
}

}  // namespace

DirectPolicy::DirectPolicy(const std::string& plugin, const std::vector<std::pair<std::string, std::string>>& params,
                           const std::string& ontology)
    : library_(openPlugin(plugin)), policy_(makePolicy(library_, params, ontology)) {}

std::vector<float> DirectPolicy::compute(const BatchData& batch) {
  std::vector<float> weights(batch.size(), -7.0F);
  const swicp_weight_batch view = batch.view();
  char error[SWICP_WEIGHT_ERROR_SIZE] = {0};
  if (library_->descriptor().compute(policy_.get(), &view, weights.data(), error, sizeof(error)) != SWICP_OK) {
    throw WeightError(WeightError::Kind::compute_failed, error);
  }
  return weights;
}

void createDirect(const std::string& plugin, const std::vector<std::pair<std::string, std::string>>& params,
                  const std::string& ontology) {
  const auto library = openPlugin(plugin);
  makePolicy(library, params, ontology);
}

std::filesystem::path testPluginDir() { return SWICP_TEST_PLUGIN_DIR; }
std::filesystem::path builtinPluginDir() { return builtinPluginDirs().front(); }

const LabelMap& labels(const std::string& ontology) {
  static std::map<std::string, LabelMap> cache;
  auto it = cache.find(ontology);
  if (it == cache.end()) it = cache.emplace(ontology, LabelMap::builtin(ontology)).first;
  return it->second;
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "swicp_weighting_XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::permissions(path_, std::filesystem::perms::owner_all, ec);
  std::filesystem::remove_all(path_, ec);
}

}  // namespace swicp::test
