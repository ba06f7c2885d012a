// rho (paper: Huber) as an IRLS weight w(r) of the point-to-plane residual r with scale c:
//   huber          w = 1 for |r| <= c, else c / |r|
//   cauchy         w = 1 / (1 + (r/c)^2)
//   geman_mcclure  w = 1 / (1 + (r/c)^2)^2
//   tukey          w = (1 - (r/c)^2)^2 for |r| <= c, else 0
// c is `scale` (metres) or, with adaptive = true, c = adaptive_factor * 1.4826 * MAD(r) clamped to
// [min_scale, max_scale]: 1.4826 * MAD is a robust estimate of the residual standard deviation that a
// few gross outliers cannot inflate (MAD = median |r_i - median r| of the batch). Large batches use an
// evenly strided subset of `mad_samples` residuals: the median of 4096 samples is within ~2 % of the
// batch's (standard error ~1.25 sigma / sqrt(n)), at a fraction of the cost of two selections over all.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

enum class Kernel { huber, cauchy, geman_mcclure, tukey };

Kernel kernelFromName(const std::string& name) {
  if (name == "cauchy") return Kernel::cauchy;
  if (name == "geman_mcclure") return Kernel::geman_mcclure;
  if (name == "tukey") return Kernel::tukey;
  return Kernel::huber;  // the range check admits only the four names
}

float kernelWeight(Kernel kernel, float r, float c) {
  const float a = std::fabs(r);
  const float u2 = (r / c) * (r / c);
  switch (kernel) {
    case Kernel::huber:
      return a <= c ? 1.0F : c / a;
    case Kernel::cauchy:
      return 1.0F / (1.0F + u2);
    case Kernel::geman_mcclure:
      return 1.0F / ((1.0F + u2) * (1.0F + u2));
    case Kernel::tukey:
      return a <= c ? (1.0F - u2) * (1.0F - u2) : 0.0F;
  }
  return 1.0F;
}

class RobustKernel {
 public:
  static constexpr std::array<swicp_param_doc, 7> kParams = {{
      {"kernel", "huber", "huber|cauchy|geman_mcclure|tukey", "robust kernel turned into an IRLS weight"},
      {"scale", "0.1", "(0, 100]", "kernel scale c in metres (used when adaptive = false)"},
      {"adaptive", "false", "true|false", "c = adaptive_factor * 1.4826 * MAD of the batch's residuals"},
      {"adaptive_factor", "1.345", "(0, 100]", "multiple of the robust sigma (1.345: Huber's 95 % efficiency)"},
      {"min_scale", "0.01", "(0, 100]", "lower clamp of the adaptive scale, metres"},
      {"max_scale", "1.0", "(0, 100]", "upper clamp of the adaptive scale, metres"},
      {"mad_samples", "4096", "integer [0, 1000000000]", "residuals (evenly strided) used for the MAD; 0 = all"},
  }};

  static std::unique_ptr<RobustKernel> create(const swicp::plugin::CreateContext& context) {
    const auto& p = context.params;
    auto policy = std::make_unique<RobustKernel>();
    policy->kernel_ = kernelFromName(p.text("kernel"));
    policy->scale_ = static_cast<float>(p.real("scale"));
    policy->adaptive_ = p.flag("adaptive");
    policy->factor_ = p.real("adaptive_factor");
    policy->min_scale_ = p.real("min_scale");
    policy->max_scale_ = p.real("max_scale");
    policy->mad_samples_ = static_cast<std::size_t>(p.integer("mad_samples"));
    if (policy->min_scale_ > policy->max_scale_) {
      throw swicp::plugin::ParameterError(p.where() + "min_scale must not exceed max_scale");
    }
    return policy;
  }

  void compute(const swicp_weight_batch& batch, float* weights) {
    const float c = adaptive_ ? adaptiveScale(batch) : scale_;
    for (std::size_t i = 0; i < batch.count; ++i) weights[i] = kernelWeight(kernel_, batch.residual[i], c);
  }

 private:
  float median(std::vector<float>& values) const {
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
  }

  float adaptiveScale(const swicp_weight_batch& batch) {
    const std::size_t n = batch.count;
    const std::size_t stride = mad_samples_ == 0 || n <= mad_samples_ ? 1 : (n + mad_samples_ - 1) / mad_samples_;
    scratch_.clear();
    for (std::size_t i = 0; i < n; i += stride) scratch_.push_back(batch.residual[i]);
    const float center = median(scratch_);
    for (auto& value : scratch_) value = std::fabs(value - center);
    const double sigma = 1.4826 * static_cast<double>(median(scratch_));
    return static_cast<float>(std::clamp(factor_ * sigma, min_scale_, max_scale_));
  }

  Kernel kernel_ = Kernel::huber;
  float scale_ = 0.1F;
  bool adaptive_ = false;
  double factor_ = 1.345;
  double min_scale_ = 0.01;
  double max_scale_ = 1.0;
  std::size_t mad_samples_ = 4096;
  std::vector<float> scratch_;  // compute() is never called concurrently on one policy (ABI rule)
};

}  // namespace

SWICP_WEIGHT_PLUGIN(RobustKernel, "robust_kernel", "1.0.0")
