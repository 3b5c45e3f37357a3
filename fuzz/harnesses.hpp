#pragma once
// The input readers under a fuzzer: every input must end in a result or a gbmlab::InputError
// (a clear message); anything else (another exception, a crash, a sanitizer finding) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.hpp"

namespace gbmlab::fuzz {

template <typename F>
int guarded(const std::uint8_t* data, std::size_t size, F&& read) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    read(text);
  } catch (const gbmlab::InputError&) {
    // the expected answer to a bad file
  }
  return 0;
}

}  // namespace gbmlab::fuzz
