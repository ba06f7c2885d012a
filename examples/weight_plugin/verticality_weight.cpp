// Example weight policy: trust walls, poles and trunks more than the ground.
//
// The ground pins only height, roll and pitch, and where it is unreliable (snow, deformable or
// overgrown terrain) its residuals are the noisiest ones. This policy returns
//     w = floor + (1 - floor) * (1 - |n_z|)^power
// where n_z is the vertical component of the map normal (swicp_weight_batch::target_normal, world
// frame; the world's z is the first scan's up). A wall gets 1, level ground `floor`. It is an
// illustration of the plugin interface, not a recommended setting; it composes with the built-in
// stages by the pipeline's product, like any other stage.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

class VerticalityWeight {
 public:
  // Every key a user may set, its default, its range (validated before create) and what it does.
  static constexpr std::array<swicp_param_doc, 2> kParams = {{
      {"power", "1", "(0, 10]", "sharpness: higher values favour steeper surfaces more"},
      {"floor", "0.2", "[0, 1]", "weight of a correspondence on level ground (|n_z| = 1)"},
  }};

  static std::unique_ptr<VerticalityWeight> create(const swicp::plugin::CreateContext& context) {
    return std::make_unique<VerticalityWeight>(context.params.real("power"), context.params.real("floor"));
  }

  VerticalityWeight(double power, double floor) : power_(power), floor_(floor) {}

  void compute(const swicp_weight_batch& batch, float* weights) const {
    for (std::size_t i = 0; i < batch.count; ++i) {
      const double n_z = std::clamp(std::abs(static_cast<double>(batch.target_normal[3 * i + 2])), 0.0, 1.0);
      weights[i] = static_cast<float>(floor_ + (1.0 - floor_) * std::pow(1.0 - n_z, power_));
    }
  }

 private:
  double power_;
  double floor_;
};

}  // namespace

SWICP_WEIGHT_PLUGIN(VerticalityWeight, "verticality_weight", "1.0.0")
