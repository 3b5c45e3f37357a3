add_library(gbmlab_dem_lab material.cpp servo.cpp genesis.cpp grains.cpp specimen.cpp gauge.cpp membrane.cpp lab.cpp lab_output.cpp)
add_library(gbmlab::dem_lab ALIAS gbmlab_dem_lab)
target_include_directories(gbmlab_dem_lab PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(gbmlab_dem_lab PUBLIC cxx_std_20)
target_link_libraries(gbmlab_dem_lab PUBLIC gbmlab::dem_engine nlohmann_json::nlohmann_json
                      PRIVATE tomlplusplus::tomlplusplus CGAL::CGAL gbmlab::warnings)
