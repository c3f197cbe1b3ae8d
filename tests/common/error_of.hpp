#pragma once
// The message of the mdp::Error a callable throws, for tests of error messages.
#include <string>

#include <gtest/gtest.h>

#include "mdp/error.hpp"

namespace mdp::test {

/// The message of the mdp::Error `f` throws (a test failure when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an mdp::Error";
  return {};
}

}  // namespace mdp::test
