#pragma once
// The message of the InputError a call throws, or "" when it throws none (tests of refusals).
#include <functional>
#include <string>

#include "common/error.hpp"

namespace gbmlab::testing {

inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace gbmlab::testing
