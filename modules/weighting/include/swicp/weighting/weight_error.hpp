#pragma once
// Failures of plugin loading and weight composition, told apart by kind so a caller (and a test) can
// react to "plugin missing" differently from "plugin rejected its parameters".
#include <string>
#include <string_view>

#include "swicp/core/error.hpp"

namespace swicp {

class WeightError : public Error {
 public:
  enum class Kind {
    not_found,       // no plugin file of that name in any searched directory
    missing_symbol,  // the library loads but does not export SWICP_WEIGHT_PLUGIN_SYMBOL
    abi_mismatch,    // wrong ABI version, too small descriptor, incomplete descriptor or wrong name
    create_failed,   // the plugin's create() returned NULL (its message is included)
    bad_parameter,   // unknown or out-of-range key in [pipeline] or [stage.*]
    compute_failed,  // a plugin's compute() reported an error
    insecure,        // world-writable plugin file or directory: refused, loading is code execution
    load_failed,     // dlopen itself failed (unresolved symbols, not a shared library, ...)
  };

  WeightError(Kind kind, const std::string& message) : Error(message), kind_(kind) {}
  [[nodiscard]] Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

std::string_view weightErrorKindName(WeightError::Kind kind);

}  // namespace swicp
