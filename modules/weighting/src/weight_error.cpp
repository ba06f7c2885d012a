#include "swicp/weighting/weight_error.hpp"

namespace swicp {

std::string_view weightErrorKindName(WeightError::Kind kind) {
  switch (kind) {
    case WeightError::Kind::not_found:
      return "not_found";
    case WeightError::Kind::missing_symbol:
      return "missing_symbol";
    case WeightError::Kind::abi_mismatch:
      return "abi_mismatch";
    case WeightError::Kind::create_failed:
      return "create_failed";
    case WeightError::Kind::bad_parameter:
      return "bad_parameter";
    case WeightError::Kind::compute_failed:
      return "compute_failed";
    case WeightError::Kind::insecure:
      return "insecure";
    case WeightError::Kind::load_failed:
      return "load_failed";
  }
  return "unknown";
}

}  // namespace swicp
