# gbmlab::warnings: the warning set every gbmlab target links PRIVATE.
add_library(gbmlab_warnings INTERFACE)
add_library(gbmlab::warnings ALIAS gbmlab_warnings)
target_compile_options(gbmlab_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wno-missing-field-initializers  # XxxDef structs are meant to be partly initialised
  $<$<BOOL:${GBMLAB_WERROR}>:-Werror>)
if(GBMLAB_SANITIZE)
  # Any finding is fatal: a sanitizer report fails the test that triggered it.
  target_compile_options(gbmlab_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(gbmlab_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(GBMLAB_FUZZ)
  # Coverage for libFuzzer in every gbmlab library; the harnesses link the fuzzer itself.
  target_compile_options(gbmlab_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()
