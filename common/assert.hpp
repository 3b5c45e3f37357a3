#pragma once
// Invariants. A failed one is a bug in gbmlab, never bad input (that is throw_input_error): it
// throws InternalError naming the source line and the condition, and the CLI exits 4 with
// "internal error". On in every build; keep it out of per-contact loops.
#include <stdexcept>
#include <string>

namespace gbmlab {

class InternalError : public std::logic_error {
public:
  using std::logic_error::logic_error;
};

[[noreturn]] void internal_error(const char* file, int line, const char* condition, const std::string& what);

}  // namespace gbmlab

#define GBMLAB_ASSERT(condition, what) \
  ((condition) ? void(0) : ::gbmlab::internal_error(__FILE__, __LINE__, #condition, (what)))
