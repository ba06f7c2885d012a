#pragma once
// Parsers that only take a path get the fuzz input through a file. The file lives in one private
// folder per process (in /dev/shm when available, so libFuzzer's thousands of writes per second stay
// in memory) and is rewritten for every input.
#include <filesystem>
#include <string_view>

#include "registry.hpp"

namespace swicp::fuzz {

/// Writes input to <private folder>/<file_name> and returns that path (the same path every call).
std::filesystem::path writeTempInput(Bytes input, std::string_view file_name);

}  // namespace swicp::fuzz
