add_library(gbmlab_fitting least_squares.cpp roots.cpp minimize.cpp discrepancy.cpp power.cpp design.cpp surrogate.cpp)
add_library(gbmlab::fitting ALIAS gbmlab_fitting)
target_include_directories(gbmlab_fitting PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(gbmlab_fitting PUBLIC cxx_std_20)
# Ceres and GSL stay PRIVATE: no public header includes them.
target_link_libraries(gbmlab_fitting PUBLIC gbmlab::common Eigen3::Eigen PRIVATE Ceres::ceres GSL::gsl gbmlab::warnings)
