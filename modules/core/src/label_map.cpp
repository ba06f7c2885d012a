#include "swicp/core/label_map.hpp"
#include "swicp/core/spelling.hpp"

#include <algorithm>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/core/paths.hpp"

namespace swicp {

std::string_view categoryName(Category category) { return kCategoryNames.at(static_cast<std::size_t>(category)); }

std::optional<Category> categoryFromName(std::string_view name) {
  for (std::size_t i = 0; i < kCategoryCount; ++i) {
    if (kCategoryNames[i] == name) return static_cast<Category>(i);
  }
  return std::nullopt;
}

namespace {

ClassInfo parseClassEntry(const IniEntry& entry, const std::filesystem::path& file) {
  ClassInfo info;
  const long id = parseInteger(entry.key, file.string() + ":" + std::to_string(entry.line) + ": class id");
  if (id < 0 || id > 0xFFFF) failAtLine(file, entry.line, "class id " + entry.key + " outside 0..65535");
  info.id = static_cast<std::uint32_t>(id);
  const auto fields = splitList(entry.value);
  if (fields.size() < 2 || fields.size() > 3) {
    failAtLine(file, entry.line, "expected 'id = name, category[, moving]', got '" + entry.value + "'");
  }
  info.name = fields[0];
  const auto category = categoryFromName(fields[1]);
  if (!category) failAtLine(file, entry.line, "unknown category '" + fields[1] + "'");
  info.category = *category;
  if (fields.size() == 3) {
    if (fields[2] != "moving") failAtLine(file, entry.line, "third field must be 'moving', got '" + fields[2] + "'");
    info.moving = true;
  }
  return info;
}

}  // namespace

LabelMap LabelMap::load(const std::filesystem::path& file) {
  const IniDocument doc = IniDocument::load(file);
  LabelMap map;
  const auto name = doc.get("ontology", "name");
  if (!name || name->empty()) fail(file, "missing [ontology] name");
  map.ontology_ = *name;
  const IniSection* classes = doc.section("classes");
  if (classes == nullptr || classes->entries.empty()) fail(file, "missing or empty [classes] section");
  for (const auto& entry : classes->entries) {
    ClassInfo info = parseClassEntry(entry, file);
    if (map.byName(info.name) != nullptr) failAtLine(file, entry.line, "duplicate class name '" + info.name + "'");
    if (map.by_id_.count(info.id) != 0) failAtLine(file, entry.line, "duplicate class id " + entry.key);
    map.by_id_.emplace(info.id, map.classes_.size());
    map.classes_.push_back(std::move(info));
  }
  return map;
}

LabelMap LabelMap::builtin(std::string_view ontology) {
  return load(findConfigFile(std::filesystem::path("labels") / (std::string(ontology) + ".ini")));
}

const ClassInfo* LabelMap::byId(std::uint32_t label_word) const {
  const auto it = by_id_.find(semanticId(label_word));
  return it == by_id_.end() ? nullptr : &classes_[it->second];
}

const ClassInfo* LabelMap::byName(std::string_view name) const {
  for (const auto& info : classes_) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

Category LabelMap::categoryOf(std::uint32_t label_word) const {
  const ClassInfo* info = byId(label_word);
  return info == nullptr ? Category::void_ : info->category;
}

bool LabelMap::isMoving(std::uint32_t label_word) const {
  const ClassInfo* info = byId(label_word);
  return info != nullptr && info->moving;
}

std::string LabelMap::closestClassName(std::string_view name) const {
  std::vector<std::string> names;
  names.reserve(classes_.size());
  for (const auto& info : classes_) names.push_back(info.name);
  return closestMatch(name, names);
}

}  // namespace swicp
