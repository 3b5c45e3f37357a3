add_library(gbmlab_dem_engine world.cpp broad_phase.cpp step.cpp scene.cpp checkpoint.cpp integrate.cpp lanes.cpp models/parallel_bond_lanes.cpp)
add_library(gbmlab::dem_engine ALIAS gbmlab_dem_engine)
target_include_directories(gbmlab_dem_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(gbmlab_dem_engine PUBLIC cxx_std_20)
# No fused multiply-adds: the same source must give the same bits whatever the code path (Box2D
# does the same). PUBLIC: the model kernels are inline and compiled where they are instantiated.
target_compile_options(gbmlab_dem_engine PUBLIC -ffp-contract=off)
target_link_libraries(gbmlab_dem_engine PUBLIC gbmlab::common OpenMP::OpenMP_CXX PRIVATE nlohmann_json::nlohmann_json gbmlab::warnings)
