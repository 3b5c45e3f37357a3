# Benchmarks: plain executables, results in RESULTS.md (command, machine, peer in the same run).
add_executable(gbmlab_dem_bench dem_bench.cpp)
target_link_libraries(gbmlab_dem_bench PRIVATE gbmlab::dem_engine CLI11::CLI11 gbmlab::warnings)
set_target_properties(gbmlab_dem_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
