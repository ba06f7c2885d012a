// pi (geometry): trust a correspondence as much as its map point lies on a well-defined plane,
//     w = floor + (1 - floor) * planarity^power,
// planarity in [0, 1] from the map's local PCA (1 - l0 / l1, swicp_weight_batch::target_planarity).
// Point-to-plane ICP reads each residual along the map normal; in grass, a bush or a tree crown that
// normal is the noise of a few scattered returns, and its residual says little about the pose. Unlike a
// class weight it needs no labels and separates a mown trail (planar) from the meadow beside it, which
// carry the same class. The defaults (4, 0.05) are what RELLIS-3D's default.ini chose by its rule;
// why that file uses the stage and SemanticKITTI's does not: docs/results.md ("Planarity weights").
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

class Planarity {
 public:
  static constexpr std::array<swicp_param_doc, 2> kParams = {{
      {"power", "4", "(0, 10]", "sharpness: higher values suppress non-planar map points more"},
      {"floor", "0.05", "[0, 1]", "weight of a correspondence whose map point has planarity 0"},
  }};

  static std::unique_ptr<Planarity> create(const swicp::plugin::CreateContext& context) {
    return std::make_unique<Planarity>(context.params.real("power"), context.params.real("floor"));
  }

  Planarity(double power, double floor) : power_(power), floor_(floor) {}

  void compute(const swicp_weight_batch& batch, float* weights) const {
    const float* planarity = swicp::plugin::targetPlanarity(batch);
    if (planarity == nullptr) {  // a host without planarity: neutral rather than a guess
      std::fill(weights, weights + batch.count, 1.0F);
      return;
    }
    for (std::size_t i = 0; i < batch.count; ++i) {
      // NaN (never written by this host, but the field is the host's) counts as no plane: the floor.
      const double p = planarity[i] >= 0.0F ? std::min(static_cast<double>(planarity[i]), 1.0) : 0.0;
      weights[i] = static_cast<float>(floor_ + (1.0 - floor_) * std::pow(p, power_));
    }
  }

 private:
  double power_;
  double floor_;
};

}  // namespace

SWICP_WEIGHT_PLUGIN(Planarity, "planarity", "1.0.0")
