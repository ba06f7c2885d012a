#pragma once
// The ICP loop's settings, with the one set of defaults SemanticICP starts from and the odometry's
// [registration] section reads (its KeyTable rows are here, beside the defaults they document).
namespace swicp {
template <typename Settings>
class KeyTable;
}  // namespace swicp

namespace swicp::registration {

struct IcpSettings {
  int max_iterations = 30;
  /// m; converged when an update moves less (1e-4 costs ~60 % more iterations for no accuracy on the
  /// odometry's scans: docs/performance.md).
  double translation_epsilon = 1e-3;
  double rotation_epsilon = 1e-3;      ///< rad; ... and turns less
  double degeneracy_threshold = 1e-2;  ///< eigenvalue / largest eigenvalue below which a direction is held
  int steps_per_iteration = 1;         ///< Gauss-Newton steps per correspondence search

  /// The [registration] rows of the configuration's key table (swicp/core/key_table.hpp).
  static const KeyTable<IcpSettings>& table();
};

}  // namespace swicp::registration
