// Deliberately broken plugins for the loader tests, written against the raw C ABI (no helpers) so
// each can break exactly one rule. TEST_PLUGIN_KIND selects the variant at compile time.
#include <cstddef>
#include <cstring>

#include "swicp/weighting/plugin_api.h"

namespace {

[[maybe_unused]] swicp_weight_policy* createOk(const swicp_create_args*, char*, size_t) {
  static int token = 0;
  return reinterpret_cast<swicp_weight_policy*>(&token);
}

[[maybe_unused]] swicp_weight_policy* createFails(const swicp_create_args* args, char* error, size_t size) {
  const char* message = "deliberate failure: the sensor model file is missing";
  if (args != nullptr && size > 0) {
    std::strncpy(error, message, size - 1);
    error[size - 1] = '\0';
  }
  return nullptr;
}

void destroyNothing(swicp_weight_policy*) {}

int computeOnes(swicp_weight_policy*, const swicp_weight_batch* batch, float* weights, char*, size_t) {
  for (size_t i = 0; i < batch->count; ++i) weights[i] = 1.0F;
  return SWICP_OK;
}

#if TEST_PLUGIN_KIND == 1  // wrong ABI version
constexpr uint32_t kAbi = 99;
#else
constexpr uint32_t kAbi = SWICP_WEIGHT_ABI_VERSION;
#endif
#if TEST_PLUGIN_KIND == 2  // descriptor from an older, smaller layout
constexpr uint32_t kSize = 16;
#elif TEST_PLUGIN_KIND == 5  // the first ABI 1 layout, built before report was appended
constexpr uint32_t kSize = offsetof(swicp_weight_plugin_descriptor, report);
#else
constexpr uint32_t kSize = sizeof(swicp_weight_plugin_descriptor);
#endif
#if TEST_PLUGIN_KIND == 4  // claims another plugin's name
constexpr const char* kName = "somebody_else";
#else
constexpr const char* kName = TEST_PLUGIN_NAME;
#endif
#if TEST_PLUGIN_KIND == 3
constexpr auto kCreate = &createFails;
#else
constexpr auto kCreate = &createOk;
#endif

// report stays null: the host must not read it when kSize does not cover it (kind 5).
const swicp_weight_plugin_descriptor kDescriptor = {kAbi, kSize,   kName,           "0.0.1",      "test", nullptr,
                                                    0,    kCreate, &destroyNothing, &computeOnes, nullptr};

}  // namespace

#if TEST_PLUGIN_KIND == 0  // no entry point: exports a differently named symbol only
extern "C" SWICP_WEIGHT_PLUGIN_EXPORT const swicp_weight_plugin_descriptor* swicp_weight_plugin_v0(void) {
  return &kDescriptor;
}
#else
extern "C" SWICP_WEIGHT_PLUGIN_EXPORT const swicp_weight_plugin_descriptor* SWICP_WEIGHT_PLUGIN_ENTRY_NAME(void) {
  return &kDescriptor;
}
#endif
