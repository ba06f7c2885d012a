// gamma (paper): 1 for a stable map point, one observed in at least k frames, else `unstable_weight`;
// with ramp r > 0 the weight rises linearly from `unstable_weight` at k - r observations to 1 at k.
#include <algorithm>
#include <array>
#include <memory>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

class Stability {
 public:
  static constexpr std::array<swicp_param_doc, 3> kParams = {{
      {"min_observations", "3", "integer [1, 100000]",
       "k: frames a map point must have been observed in to count as stable"},
      {"ramp", "0", "[0, 100000]", "soft ramp width in observations; 0 = hard step at k"},
      {"unstable_weight", "0", "[0, 1]", "weight of a map point observed in fewer than k - ramp frames"},
  }};

  static std::unique_ptr<Stability> create(const swicp::plugin::CreateContext& context) {
    const auto& p = context.params;
    return std::make_unique<Stability>(static_cast<double>(p.integer("min_observations")), p.real("ramp"),
                                       p.real("unstable_weight"));
  }

  Stability(double k, double ramp, double unstable) : k_(k), ramp_(ramp), unstable_(unstable) {}

  void compute(const swicp_weight_batch& batch, float* weights) const {
    for (std::size_t i = 0; i < batch.count; ++i) weights[i] = gamma(static_cast<double>(batch.target_observations[i]));
  }

 private:
  [[nodiscard]] float gamma(double observations) const {
    if (observations >= k_) return 1.0F;
    if (ramp_ <= 0.0) return static_cast<float>(unstable_);
    const double t = std::clamp((observations - (k_ - ramp_)) / ramp_, 0.0, 1.0);
    return static_cast<float>(unstable_ + (1.0 - unstable_) * t);
  }

  double k_;
  double ramp_;
  double unstable_;
};

}  // namespace

SWICP_WEIGHT_PLUGIN(Stability, "stability", "1.0.0")
