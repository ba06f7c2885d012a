// The per-point sidecar readers: readLabels, readProbabilities, readPointTimes.
// Byte 0 picks the reader (bits 0-1) and the expected count (bits 2-3: the file's own word count,
// or one less / one more, so size mismatches are exercised too); the rest is the file.
#include <cmath>
#include <cstring>

#include "registry.hpp"
#include "swicp/io/scan_io.hpp"
#include "temp_input.hpp"

namespace swicp::fuzz {

namespace {

std::size_t expectedCount(std::uint8_t mode, std::size_t file_size) {
  const std::size_t words = file_size / 4;
  switch ((mode >> 2U) & 3U) {
    case 2:
      return words == 0 ? 0 : words - 1;
    case 3:
      return words + 1;
    default:
      return words;
  }
}

template <typename T>
void checkValues(const std::vector<T>& values, Bytes file, std::size_t expected) {
  require(file.size() == 4 * expected, "accepted a file whose size is not 4 * expected_count");
  require(values.size() == expected, "returned a count other than expected_count");
  require(expected == 0 || std::memcmp(values.data(), file.data(), file.size()) == 0, "values differ from the bytes");
}

void runLabels(Bytes input) {
  if (input.empty()) return;
  const std::uint8_t mode = input[0];
  const Bytes file = input.subspan(1);
  const auto path = writeTempInput(file, "sidecar.bin");
  const std::size_t expected = expectedCount(mode, file.size());
  const auto copy = writeTempInput({}, "copy.bin");
  switch (mode & 3U) {
    case 0:
    case 3: {
      const auto labels = io::readLabels(path, expected);
      checkValues(labels, file, expected);
      io::writeLabels(copy, labels);
      require(io::readLabels(copy, expected) == labels, "label round trip differs");
      break;
    }
    case 1: {
      const auto probabilities = io::readProbabilities(path, expected);
      checkValues(probabilities, file, expected);
      for (const float p : probabilities)
        require(std::isfinite(p) && p >= 0.0F && p <= 1.0F, "probability outside [0,1]");
      io::writeProbabilities(copy, probabilities);
      require(io::readProbabilities(copy, expected) == probabilities, "probability round trip differs");
      break;
    }
    default: {
      const auto times = io::readPointTimes(path, expected);
      checkValues(times, file, expected);
      for (const float t : times) require(std::isfinite(t), "non-finite point time");
      io::writePointTimes(copy, times);
      require(io::readPointTimes(copy, expected) == times, "point-time round trip differs");
      break;
    }
  }
}

const bool registered = registerHarness("labels", &runLabels);

}  // namespace

}  // namespace swicp::fuzz
