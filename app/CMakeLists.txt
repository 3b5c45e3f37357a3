add_executable(gbmlab main.cpp options.cpp hb_commands.cpp rockmass_commands.cpp dem_commands.cpp dem_lab_commands.cpp dem_compare_commands.cpp diagnose_commands.cpp calibrate_commands.cpp)
target_link_libraries(gbmlab PRIVATE gbmlab::reports gbmlab::dem_lab gbmlab::calibration gbmlab::dem_diagnosis gbmlab::ensemble CLI11::CLI11 gbmlab::warnings)
# `gbmlab report` runs on the shipped lab data without arguments.
target_compile_definitions(gbmlab PRIVATE GBMLAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
set_target_properties(gbmlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
