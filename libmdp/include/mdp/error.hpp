#pragma once
#include <stdexcept>
#include <string>

namespace mdp {

/// Any error the user can act on (bad input, bad file, refused policy). The `mdp` program prints
/// what() and exits non-zero; it never reaches the user as a crash.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration error; what() reads "FILE:LINE:COL: key.path: message".
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A non-finite value or a diverging computation, caught where it appears.
class NumericError : public Error {
 public:
  using Error::Error;
};

}  // namespace mdp
