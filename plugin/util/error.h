#pragma once

#include <stdexcept>
#include <string>

namespace accattack {

// Bad input from the user (configuration, expressions, parameters). Exit code 2.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The simulator failed (SUMO error, lost connection). Exit code 3.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Shortest round-trip decimal text of a double ("0.1", "1e+09", "nan").
std::string FormatNumber(double value);

}  // namespace accattack
