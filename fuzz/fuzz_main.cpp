// libFuzzer entry point shared by every fuzz executable: each executable links exactly one harness
// (see harness/registry.hpp). Rejection with swicp::Error is the expected outcome for most inputs;
// anything else (another exception, a broken invariant) aborts so libFuzzer records the input.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "harness/registry.hpp"

namespace {

const swicp::fuzz::Harness& theHarness() {
  static const swicp::fuzz::Harness& harness = []() -> const swicp::fuzz::Harness& {
    const auto& all = swicp::fuzz::registeredHarnesses();
    if (all.size() != 1) {
      std::fprintf(stderr, "fuzz executable must link exactly one harness, found %zu\n", all.size());
      std::abort();
    }
    return all.front();
  }();
  return harness;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& harness = theHarness();
  try {
    harness.run(swicp::fuzz::Bytes(data, size));
  } catch (const swicp::Error&) {
    // documented rejection
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[%s] unexpected exception: %s\n", harness.name.c_str(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "[%s] unexpected non-std exception\n", harness.name.c_str());
    std::abort();
  }
  return 0;
}
