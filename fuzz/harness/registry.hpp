#pragma once
// One fuzz harness per parser. A harness feeds raw bytes to a parser and checks what the parser
// promises about accepted input (finite numbers, consistent counts). The same harnesses drive the
// libFuzzer executables (fuzz/fuzz_main.cpp) and the corpus regression test (test/reliability/), so a
// crash input found by the fuzzer is replayed exactly as it was found.
//
// Contract of a harness: it returns normally when the parser accepted the input, lets swicp::Error
// escape when the parser rejected it (the documented behaviour for bad input), and throws
// InvariantViolation when the parser accepted input but returned something it must never return.
// Any other exception or a crash is a bug in the parser.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace swicp::fuzz {

using Bytes = std::span<const std::uint8_t>;
using HarnessFunction = void (*)(Bytes input);

struct Harness {
  std::string name;  // also the corpus folder name: fuzz/corpus/<name>/
  HarnessFunction run = nullptr;
};

/// A parser broke one of its promises on input it accepted (not a swicp::Error on purpose).
class InvariantViolation : public std::logic_error {
 public:
  explicit InvariantViolation(const std::string& what) : std::logic_error(what) {}
};

/// Called from a static initialiser in each harness .cpp; returns true so it can initialise a bool.
bool registerHarness(std::string name, HarnessFunction run);
/// Every harness linked into this executable, sorted by name.
const std::vector<Harness>& registeredHarnesses();

/// Throws InvariantViolation(message) unless condition holds.
void require(bool condition, const std::string& message);

/// Runs f and swallows swicp::Error: for calls that may legitimately reject what came before.
template <typename F>
void ignoreRejection(F&& f);

}  // namespace swicp::fuzz

#include "swicp/core/error.hpp"

template <typename F>
void swicp::fuzz::ignoreRejection(F&& f) {
  try {
    f();
  } catch (const swicp::Error&) {
    // rejected with the documented error type: fine
  }
}
