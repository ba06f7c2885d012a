#pragma once
// A per-test scratch folder under the system temp dir, removed afterwards.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "swicp/core/error.hpp"

namespace swicp::test {

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("swicp_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  [[nodiscard]] std::filesystem::path path(const std::string& name) const { return dir_ / name; }

  static void writeText(const std::filesystem::path& file, const std::string& text) {
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << text;
  }

  template <typename T>
  static void writeRaw(const std::filesystem::path& file, const std::vector<T>& values) {
    std::filesystem::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(T)));
  }

  std::filesystem::path dir_;
};

/// The message of the swicp::Error thrown by f, or "" when nothing (or something else) was thrown.
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const swicp::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace swicp::test
