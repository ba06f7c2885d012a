#include "registry.hpp"

#include <algorithm>

namespace swicp::fuzz {

namespace {

std::vector<Harness>& mutableRegistry() {
  static std::vector<Harness> harnesses;  // function-local: safe from static-initialisation order
  return harnesses;
}

}  // namespace

bool registerHarness(std::string name, HarnessFunction run) {
  auto& harnesses = mutableRegistry();
  harnesses.push_back(Harness{std::move(name), run});
  std::sort(harnesses.begin(), harnesses.end(), [](const Harness& a, const Harness& b) { return a.name < b.name; });
  return true;
}

const std::vector<Harness>& registeredHarnesses() { return mutableRegistry(); }

void require(bool condition, const std::string& message) {
  if (!condition) throw InvariantViolation(message);
}

}  // namespace swicp::fuzz
