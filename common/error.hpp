#pragma once
// One error path for bad input (the fmt idea): every malformed file, impossible parameter or
// unstable setting goes through throw_input_error, which names where the problem is.
//
//   throw_input_error("data/lab/intact.csv", 14, "sigma1_MPa", "not a number: '{}'", cell);
//   -> gbmlab::InputError: "data/lab/intact.csv:14: sigma1_MPa: not a number: 'abc'"
//
// Numerical outcomes (a fit that does not converge) are results, not exceptions; bugs are asserts.
#include <cstddef>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

namespace gbmlab {

class InputError : public std::runtime_error {
public:
  InputError(std::string file, std::size_t line, std::string field, const std::string& why);

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }   // 0 when the error is not tied to a line
  const std::string& field() const { return field_; }

private:
  std::string file_, field_;
  std::size_t line_;
};

// file may be empty (command-line input: pass the option name as field, e.g. "--gsi").
[[noreturn]] void throw_input_error(std::string file, std::size_t line, std::string field,
                                    const std::string& why);

template <typename... Args>
[[noreturn]] void throw_input_error(std::string file, std::size_t line, std::string field,
                                    fmt::format_string<Args...> why, Args&&... args) {
  throw_input_error(std::move(file), line, std::move(field),
                    fmt::format(why, std::forward<Args>(args)...));
}

// A run stopped by the user (Ctrl-C): what was written is consistent; the CLI exits 130.
class Interrupted : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// A numerical result that cannot be used (a fit that did not converge, no evaluation that
// succeeded); the CLI exits 3.
class NumericalFailure : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Checks for command-line or config parameters: a clear message instead of a silent NaN later.
void require_finite(double value, const std::string& field);
void require_range(double value, double lo, double hi, const std::string& field);
void require_positive(double value, const std::string& field);
void require_non_negative(double value, const std::string& field);

}  // namespace gbmlab
