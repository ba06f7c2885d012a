#pragma once
// Convenience layer for plugin authors (C++ standard library only, header-only).
//
// Write a class with
//   static constexpr std::array<swicp_param_doc, N> kParams = {{...}};   // key, default, range, doc
//   static std::unique_ptr<MyPolicy> create(const swicp::plugin::CreateContext& context);
//   void compute(const swicp_weight_batch& batch, float* weights);
// and put SWICP_WEIGHT_PLUGIN(MyPolicy, "my_name", "1.0.0") in one .cpp. The macro defines the descriptor
// and the exported entry point; every exception is caught at the boundary and returned as text.
//
// Range grammar of swicp_param_doc::range (validated by Params before create() runs):
//   "any: <words>"                 free text, the plugin checks it
//   ["integer "] alt ("|" alt)*    each alt a literal word or an interval "[a, b]", "(a, b)", "[a, inf)"
// e.g. "huber|cauchy", "(0, inf)", "integer [1, 1000]", "auto|(0, inf)", "true|false".
// A key ending in ".<name>" (e.g. "class.<name>") is a family: any "class.xyz" key matches it.
//
// The helpers live in four headers, one concern each; this one includes them all:
//   plugin_text.hpp      errors (PluginError, ParameterError) and string utilities
//   plugin_params.hpp    the range grammar and Params
//   plugin_ontology.hpp  Ontology and the standard categories
//   plugin_adapter.hpp   CreateContext, the C++-to-C adapter and SWICP_WEIGHT_PLUGIN
#include "swicp/weighting/plugin_adapter.hpp"
#include "swicp/weighting/plugin_ontology.hpp"
#include "swicp/weighting/plugin_params.hpp"
#include "swicp/weighting/plugin_text.hpp"
