add_executable(gbmlab main.cpp options.cpp hb_commands.cpp rockmass_commands.cpp dem_commands.cpp dem_lab_commands.cpp dem_compare_commands.cpp diagnose_commands.cpp calibrate_commands.cpp)
target_link_libraries(gbmlab PRIVATE gbmlab::reports gbmlab::dem_lab gbmlab::calibration gbmlab::dem_diagnosis gbmlab::ensemble CLI11::CLI11 gbmlab::warnings)
# `gbmlab report` runs on the shipped lab data without arguments.
target_compile_definitions(gbmlab PRIVATE GBMLAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
set_target_properties(gbmlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The command files are option parsing and glue (CLI11 is header-only: ~1/3 of the CLI's build at
# -O3); the work runs in the libraries, built -O3. -O1 keeps IEEE arithmetic, so results are the same bits.
target_compile_options(gbmlab PRIVATE $<$<CONFIG:Release>:-O1>)
