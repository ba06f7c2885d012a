// swicp::LabelMap::load on an arbitrary file (it only takes a path).
#include <string>

#include "registry.hpp"
#include "swicp/core/label_map.hpp"
#include "temp_input.hpp"

namespace swicp::fuzz {

namespace {

void runLabelMap(Bytes input) {
  const auto map = LabelMap::load(writeTempInput(input, "labels.ini"));
  require(!map.ontology().empty(), "accepted a map without an ontology name");
  require(!map.classes().empty(), "accepted a map without classes");
  for (const auto& info : map.classes()) {
    require(info.id <= 0xFFFFU, "class id above 16 bits");
    const ClassInfo* by_id = map.byId(info.id);
    require(by_id == &info, "byId does not find the class");
    require(map.byName(info.name) == &info, "byName does not find the class");
    require(categoryFromName(categoryName(info.category)) == info.category, "category name does not round-trip");
    // The instance id in the high 16 bits must never change the class.
    require(map.byId(info.id | 0xABCD0000U) == &info, "instance bits change the class");
    require(map.categoryOf(info.id) == info.category, "categoryOf disagrees with byId");
    require(map.isMoving(info.id) == info.moving, "isMoving disagrees with byId");
    (void)map.closestClassName(info.name + "x");
  }
  (void)map.categoryOf(0xFFFFFFFFU);
}

const bool registered = registerHarness("label_map", &runLabelMap);

}  // namespace

}  // namespace swicp::fuzz
