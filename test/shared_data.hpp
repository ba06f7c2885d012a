#pragma once
// The real recordings in ../shared/data: tests that need them skip cleanly where the folder is absent
// (a developer's checkout), but fail in CI (CI set), where the data is always present: a test must never
// pass there because its data went missing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace swicp::test {

inline const std::filesystem::path kSharedData = SWICP_SHARED_DATA_DIR;

inline bool sharedDataRequired() { return std::getenv("CI") != nullptr; }

}  // namespace swicp::test

/// In a TEST body: FAIL in CI, GTEST_SKIP elsewhere, when `required_path` does not exist.
#define SWICP_REQUIRE_PATH(required_path)                                                                      \
  if (const std::filesystem::path swicp_required_{required_path}; !std::filesystem::exists(swicp_required_)) { \
    if (::swicp::test::sharedDataRequired()) FAIL() << "CI: " << swicp_required_ << " missing";                \
    GTEST_SKIP() << "no " << swicp_required_ << " (shared data absent)";                                       \
  }

/// The same for a path relative to ../shared/data.
#define SWICP_REQUIRE_SHARED_DATA(relative) SWICP_REQUIRE_PATH(::swicp::test::kSharedData / (relative))
