# gbmlab_add_test(<lib> SOURCES... [LABELS label] [LINK ...]): one doctest executable per library,
# run with OMP_NUM_THREADS=1 (ctest runs suites side by side on 2 cores; a test that wants more
# threads sets them itself),
# gbmlab_<lib>_tests, linked to gbmlab::<lib> when that target exists, registered test case by
# test case when doctest's CMake script exists.
include(doctest OPTIONAL RESULT_VARIABLE gbmlab_doctest_script)

function(gbmlab_add_test lib)
  cmake_parse_arguments(arg "" "LABELS" "SOURCES;LINK" ${ARGN})
  set(target gbmlab_${lib}_tests)
  # doctest's discovery reads the test list as a CMake list: a name with ';' is split into two
  # names that match no test case, and the test never runs while ctest reports it passed.
  foreach(src IN LISTS arg_SOURCES)
    file(STRINGS ${PROJECT_SOURCE_DIR}/tests/${src} split_names REGEX "TEST_CASE\\(\"[^\"]*;")
    if(split_names)
      message(FATAL_ERROR "tests/${src}: a test case name holds ';', which ctest would split (and never run): ${split_names}")
    endif()
    # doctest::Approx is absolute below 1 (tests/approx.hpp): approx() is the relative one.
    file(STRINGS ${PROJECT_SOURCE_DIR}/tests/${src} raw_approx REGEX "doctest::Approx\\(")
    foreach(line IN LISTS raw_approx)
      if(NOT line MATCHES "\\.scale\\(")
        message(FATAL_ERROR "tests/${src}: doctest::Approx without .scale() is an absolute tolerance below 1; use approx() from tests/approx.hpp: ${line}")
      endif()
    endforeach()
  endforeach()
  add_executable(${target} ${PROJECT_SOURCE_DIR}/tests/main.cpp ${arg_SOURCES})
  if(TARGET gbmlab::${lib})
    target_link_libraries(${target} PRIVATE gbmlab::${lib})
  endif()
  target_link_libraries(${target} PRIVATE ${arg_LINK} doctest::doctest gbmlab::warnings)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})  # tests/approx.hpp and friends
  target_compile_definitions(${target} PRIVATE
    GBMLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GBMLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT arg_LABELS)
    set(arg_LABELS unit)
  endif()
  if(gbmlab_doctest_script)
    # One label per suite: doctest's script forwards PROPERTIES unquoted, so a list would split.
    doctest_discover_tests(${target} WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
      PROPERTIES LABELS ${arg_LABELS} ENVIRONMENT OMP_NUM_THREADS=1)
  else()
    add_test(NAME ${target} COMMAND ${target} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(${target} PROPERTIES LABELS "${arg_LABELS}" ENVIRONMENT OMP_NUM_THREADS=1)
  endif()
endfunction()
