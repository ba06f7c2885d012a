#include "swicp/registration/icp_settings.hpp"

#include "swicp/core/key_table.hpp"

namespace swicp::registration {

const KeyTable<IcpSettings>& IcpSettings::table() {
  using S = IcpSettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> t("registration");
    t.number("max_iterations", &S::max_iterations, 1, 1000, "ICP iterations per frame");
    t.number("translation_epsilon", &S::translation_epsilon, 0.0, 1.0,
             "stop when the translation update is below this (m)");
    t.number("rotation_epsilon", &S::rotation_epsilon, 0.0, 1.0, "stop when the rotation update is below this (rad)");
    t.number("degeneracy_threshold", &S::degeneracy_threshold, 0.0, 1.0,
             "Hessian eigenvalue / largest eigenvalue below which a direction counts as unconstrained");
    t.number("steps_per_iteration", &S::steps_per_iteration, 1, 20, "Gauss-Newton steps per correspondence search");
    return t;
  }();
  return keys;
}

}  // namespace swicp::registration
