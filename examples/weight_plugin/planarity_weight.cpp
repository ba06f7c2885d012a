// Example weight policy: trust a correspondence as much as its map point lies on a well-defined plane.
//
// Point-to-plane ICP assumes the map is locally planar; on a crown or a bush the PCA normal is noise,
// and the residual along it says little about the pose. This policy returns
//     w = floor + (1 - floor) * planarity^power
// where planarity in [0, 1] comes from the map's local PCA (swicp_weight_batch::target_planarity).
// It composes with the built-in stages by the pipeline's product, like any other stage.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

class PlanarityWeight {
 public:
  // Every key a user may set, its default, its range (validated before create) and what it does.
  static constexpr std::array<swicp_param_doc, 2> kParams = {{
      {"power", "2", "(0, 10]", "sharpness: higher values suppress non-planar map points more"},
      {"floor", "0.05", "[0, 1]", "weight of a correspondence whose map point has planarity 0"},
  }};

  static std::unique_ptr<PlanarityWeight> create(const swicp::plugin::CreateContext& context) {
    return std::make_unique<PlanarityWeight>(context.params.real("power"), context.params.real("floor"));
  }

  PlanarityWeight(double power, double floor) : power_(power), floor_(floor) {}

  void compute(const swicp_weight_batch& batch, float* weights) const {
    const float* planarity = swicp::plugin::targetPlanarity(batch);
    if (planarity == nullptr) {
      // A host without planarity: stay neutral rather than guess.
      std::fill(weights, weights + batch.count, 1.0F);
      return;
    }
    for (std::size_t i = 0; i < batch.count; ++i) {
      const double p = std::clamp(static_cast<double>(planarity[i]), 0.0, 1.0);
      weights[i] = static_cast<float>(floor_ + (1.0 - floor_) * std::pow(p, power_));
    }
  }

 private:
  double power_;
  double floor_;
};

}  // namespace

SWICP_WEIGHT_PLUGIN(PlanarityWeight, "planarity_weight", "1.0.0")
