#include "swicp/odometry/frame_result.hpp"

namespace swicp::odometry {

std::string_view fallbackReasonName(FallbackReason reason) {
  switch (reason) {
    case FallbackReason::none:
      return "";
    case FallbackReason::too_few_points:
      return "too_few_points";
    case FallbackReason::too_few_correspondences:
      return "too_few_correspondences";
    case FallbackReason::low_inlier_ratio:
      return "low_inlier_ratio";
    case FallbackReason::not_converged:
      return "not_converged";
    case FallbackReason::degenerate:
      return "degenerate";
    case FallbackReason::implausible_update:
      return "implausible_update";
    case FallbackReason::unlike_recent_frames:
      return "unlike_recent_frames";
    case FallbackReason::non_finite:
      return "non_finite";
    case FallbackReason::weight_error:
      return "weight_error";
    case FallbackReason::registration_error:
      return "registration_error";
  }
  return "unknown";
}

}  // namespace swicp::odometry
