#pragma once
// Plugin helpers, ABI adapter: a C++ policy class behind the C descriptor, and SWICP_WEIGHT_PLUGIN.
#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <string_view>

#include "swicp/weighting/plugin_api.h"
#include "swicp/weighting/plugin_ontology.hpp"
#include "swicp/weighting/plugin_params.hpp"
#include "swicp/weighting/plugin_text.hpp"

namespace swicp::plugin {

/// What create() receives: validated parameters and the ontology.
struct CreateContext {
  CreateContext(const swicp_create_args& args, const swicp_param_doc* docs, std::size_t doc_count)
      : params(args, docs, doc_count), ontology(args) {}
  Params params;
  Ontology ontology;
};

/// The optional planarity array, or nullptr when the host's batch predates it or has none.
inline const float* targetPlanarity(const swicp_weight_batch& batch) {
  return batch.struct_size > offsetof(swicp_weight_batch, target_planarity) ? batch.target_planarity : nullptr;
}

/// Smallest batch layout a v1 plugin can read (everything up to target_observations).
inline constexpr std::size_t kMinimumBatchSize = offsetof(swicp_weight_batch, target_observations) + sizeof(void*);

/// Compiler and standard library that built this translation unit (informational).
inline constexpr const char* kCompilerAbi =
#if defined(__clang__)
    "clang-" __clang_version__
#elif defined(__GNUC__)
    "gcc-" __VERSION__
#else
    "unknown-compiler"
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
    " libstdc++-cxx11"
#elif defined(_LIBCPP_VERSION)
    " libc++"
#endif
    ;

/// Bridges a C++ policy class to the C descriptor; nothing thrown inside escapes.
template <typename Policy>
struct Adapter {
  static swicp_weight_policy* create(const swicp_create_args* args, char* error, std::size_t error_size) noexcept {
    try {
      if (args == nullptr || args->struct_size < sizeof(swicp_create_args)) {
        throw PluginError("host passed no or too small swicp_create_args");
      }
      const CreateContext context(*args, Policy::kParams.data(), Policy::kParams.size());
      std::unique_ptr<Policy> policy = Policy::create(context);
      if (!policy) throw PluginError(context.params.where() + "create returned nothing");
      return reinterpret_cast<swicp_weight_policy*>(policy.release());
    } catch (const std::exception& e) {
      detail::writeMessage(error, error_size, e.what());
    } catch (...) {
      detail::writeMessage(error, error_size, "unknown exception in create");
    }
    return nullptr;
  }

  static void destroy(swicp_weight_policy* policy) noexcept { delete reinterpret_cast<Policy*>(policy); }

  static int compute(swicp_weight_policy* policy, const swicp_weight_batch* batch, float* weights, char* error,
                     std::size_t error_size) noexcept {
    try {
      if (policy == nullptr || batch == nullptr || batch->struct_size < kMinimumBatchSize) {
        throw PluginError("host passed no policy, no batch or a too small swicp_weight_batch");
      }
      if (batch->count == 0) return SWICP_OK;
      if (weights == nullptr) throw PluginError("host passed no weight array");
      reinterpret_cast<Policy*>(policy)->compute(*batch, weights);
      return SWICP_OK;
    } catch (const std::exception& e) {
      detail::writeMessage(error, error_size, e.what());
    } catch (...) {
      detail::writeMessage(error, error_size, "unknown exception in compute");
    }
    return SWICP_ERROR;
  }
};

/// A policy that reports state has `std::size_t report(swicp_report_value*, std::size_t) const noexcept`.
template <typename Policy>
concept ReportsState = requires(const Policy& p, swicp_report_value* v, std::size_t n) {
  { p.report(v, n) }
  noexcept->std::same_as<std::size_t>;
};

template <typename Policy>
std::size_t reportState(const swicp_weight_policy* policy, swicp_report_value* values, std::size_t capacity) noexcept {
  if (policy == nullptr || (values == nullptr && capacity > 0)) return 0;
  return reinterpret_cast<const Policy*>(policy)->report(values, capacity);
}

/// The descriptor's report entry: reportState for a policy that reports, else none.
template <typename Policy>
constexpr std::size_t (*reportFunction())(const swicp_weight_policy*, swicp_report_value*, std::size_t) {
  if constexpr (ReportsState<Policy>) {
    return &reportState<Policy>;
  } else {
    return nullptr;
  }
}

/// Writes `name` (truncated to fit) and `value` into `out`: what a policy's report() uses.
inline void setReportValue(swicp_report_value& out, std::string_view name, double value) noexcept {
  const std::size_t n = std::min(name.size(), static_cast<std::size_t>(SWICP_REPORT_NAME_SIZE - 1));
  std::copy_n(name.data(), n, out.name);
  out.name[n] = '\0';
  out.value = value;
}

template <typename Policy>
constexpr swicp_weight_plugin_descriptor makeDescriptor(const char* name, const char* version) {
  return swicp_weight_plugin_descriptor{SWICP_WEIGHT_ABI_VERSION,
                                        static_cast<std::uint32_t>(sizeof(swicp_weight_plugin_descriptor)),
                                        name,
                                        version,
                                        kCompilerAbi,
                                        Policy::kParams.data(),
                                        Policy::kParams.size(),
                                        &Adapter<Policy>::create,
                                        &Adapter<Policy>::destroy,
                                        &Adapter<Policy>::compute,
                                        reportFunction<Policy>()};
}

}  // namespace swicp::plugin

/// Defines the plugin's descriptor and its one exported entry point (use once per plugin library).
#define SWICP_WEIGHT_PLUGIN(Policy, plugin_name, plugin_version)                                                     \
  extern "C" SWICP_WEIGHT_PLUGIN_EXPORT const swicp_weight_plugin_descriptor* SWICP_WEIGHT_PLUGIN_ENTRY_NAME(void) { \
    static const swicp_weight_plugin_descriptor descriptor =                                                         \
        ::swicp::plugin::makeDescriptor<Policy>(plugin_name, plugin_version);                                        \
    return &descriptor;                                                                                              \
  }
