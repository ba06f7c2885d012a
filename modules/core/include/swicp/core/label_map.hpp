#pragma once
// Dataset ontologies: raw semantic id -> class name -> category. Weight configs name classes and
// categories, never bare ids, so one config can serve every scene that uses the same ontology.
// The tables live in configs/labels/<ontology>.ini; see docs/datasets.md.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace swicp {

enum class Category : std::uint8_t { structure, road, ground, vegetation, vehicle, dynamic, void_ };
inline constexpr std::size_t kCategoryCount = 7;
inline constexpr std::array<std::string_view, kCategoryCount> kCategoryNames = {
    "structure", "road", "ground", "vegetation", "vehicle", "dynamic", "void"};

std::string_view categoryName(Category category);
std::optional<Category> categoryFromName(std::string_view name);

/// The semantic id of a .label word: the low 16 bits (the high 16 are the instance id).
constexpr std::uint32_t semanticId(std::uint32_t label_word) { return label_word & 0xFFFFU; }

struct ClassInfo {
  std::uint32_t id = 0;
  std::string name;
  Category category = Category::void_;
  bool moving = false;  // SemanticKITTI's moving-* ids (252-259)
};

class LabelMap {
 public:
  /// Reads configs/labels/<ontology>.ini format: "[ontology] name = ..." and "[classes] id = name, category[, moving]".
  static LabelMap load(const std::filesystem::path& file);
  /// Loads "semantickitti" or "rellis3d" from the config search path (see paths.hpp).
  static LabelMap builtin(std::string_view ontology);

  [[nodiscard]] const std::string& ontology() const { return ontology_; }
  [[nodiscard]] const std::vector<ClassInfo>& classes() const { return classes_; }
  /// Class of a raw label word (instance bits ignored); nullptr when the id is not in the ontology.
  [[nodiscard]] const ClassInfo* byId(std::uint32_t label_word) const;
  [[nodiscard]] const ClassInfo* byName(std::string_view name) const;
  /// Unknown ids fall into "void" so a stray id never crashes a weight policy.
  [[nodiscard]] Category categoryOf(std::uint32_t label_word) const;
  [[nodiscard]] bool isMoving(std::uint32_t label_word) const;
  /// The id used for points that carry no label file ("unlabeled"/"void"), 0 in both ontologies.
  [[nodiscard]] std::uint32_t unlabeledId() const { return 0; }
  /// "unknown class 'x' (did you mean 'y'?)" helper for config validation.
  [[nodiscard]] std::string closestClassName(std::string_view name) const;

 private:
  std::string ontology_;
  std::vector<ClassInfo> classes_;
  std::unordered_map<std::uint32_t, std::size_t> by_id_;
};

}  // namespace swicp
