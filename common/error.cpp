#include "common/error.hpp"

#include "common/assert.hpp"

#include <cmath>

namespace gbmlab {
namespace {
std::string locate(const std::string& file, std::size_t line, const std::string& field,
                   const std::string& why) {
  std::string where;
  if (!file.empty()) where += file + ":";
  if (line > 0) where += std::to_string(line) + ":";
  if (!where.empty()) where += " ";
  if (!field.empty()) where += field + ": ";
  return where + why;
}
}  // namespace

InputError::InputError(std::string file, std::size_t line, std::string field,
                       const std::string& why)
    : std::runtime_error(locate(file, line, field, why)),
      file_(std::move(file)),
      field_(std::move(field)),
      line_(line) {}

void throw_input_error(std::string file, std::size_t line, std::string field,
                       const std::string& why) {
  throw InputError(std::move(file), line, std::move(field), why);
}

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw_input_error("", 0, field, "must be a finite number, got {}", value);
}

void require_range(double value, double lo, double hi, const std::string& field) {
  require_finite(value, field);
  if (value < lo || value > hi)
    throw_input_error("", 0, field, "must lie in [{}, {}], got {}", lo, hi, value);
}

void require_positive(double value, const std::string& field) {
  require_finite(value, field);
  if (value <= 0) throw_input_error("", 0, field, "must be positive, got {}", value);
}

void require_non_negative(double value, const std::string& field) {
  require_finite(value, field);
  if (value < 0) throw_input_error("", 0, field, "must not be negative, got {}", value);
}

void internal_error(const char* file, int line, const char* condition, const std::string& what) {
  throw InternalError(fmt::format("{}:{}: {} ({} does not hold)", file, line, what, condition));
}

}  // namespace gbmlab
