// Test plugins written with plugin_helpers.hpp:
//  test_constant  weight = value * f, f = 1, the scan probability or |residual| (per_point)
//  test_bad_values writes NaN, -1, +inf, 0.5 repeating (the host must sanitise and count)
//  test_throws    compute throws (the adapter must turn it into SWICP_ERROR with the message)
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

class TestConstant {
 public:
  static constexpr std::array<swicp_param_doc, 2> kParams = {{
      {"value", "1", "[0, 1000]", "constant factor"},
      {"per_point", "none", "none|probability|residual", "per-correspondence factor"},
  }};
  static std::unique_ptr<TestConstant> create(const swicp::plugin::CreateContext& context) {
    auto policy = std::make_unique<TestConstant>();
    policy->value_ = static_cast<float>(context.params.real("value"));
    policy->mode_ = context.params.text("per_point");
    return policy;
  }
  void compute(const swicp_weight_batch& batch, float* weights) const {
    for (std::size_t i = 0; i < batch.count; ++i) {
      const float f = mode_ == "probability" ? batch.source_probability[i]
                      : mode_ == "residual"  ? std::fabs(batch.residual[i])
                                             : 1.0F;
      weights[i] = value_ * f;
    }
  }

 private:
  float value_ = 1.0F;
  std::string mode_;
};

class TestBadValues {
 public:
  static constexpr std::array<swicp_param_doc, 0> kParams = {};
  static std::unique_ptr<TestBadValues> create(const swicp::plugin::CreateContext&) {
    return std::make_unique<TestBadValues>();
  }
  void compute(const swicp_weight_batch& batch, float* weights) const {
    constexpr std::array<float, 4> pattern = {std::numeric_limits<float>::quiet_NaN(), -1.0F,
                                              std::numeric_limits<float>::infinity(), 0.5F};
    for (std::size_t i = 0; i < batch.count; ++i) weights[i] = pattern[i % pattern.size()];
  }
};

class TestThrows {
 public:
  static constexpr std::array<swicp_param_doc, 0> kParams = {};
  static std::unique_ptr<TestThrows> create(const swicp::plugin::CreateContext&) {
    return std::make_unique<TestThrows>();
  }
  void compute(const swicp_weight_batch&, float*) const { throw std::runtime_error("deliberate compute failure"); }
};

}  // namespace

#if TEST_PLUGIN_KIND == 10
SWICP_WEIGHT_PLUGIN(TestConstant, "test_constant", "0.0.1")
#elif TEST_PLUGIN_KIND == 11
SWICP_WEIGHT_PLUGIN(TestBadValues, "test_bad_values", "0.0.1")
#else
SWICP_WEIGHT_PLUGIN(TestThrows, "test_throws", "0.0.1")
#endif
