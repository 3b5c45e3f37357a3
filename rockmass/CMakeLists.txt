add_library(gbmlab_rockmass
  hoek_brown.cpp hoek_brown_3d.cpp gsi.cpp mohr_coulomb.cpp patton.cpp lab_data.cpp back_analysis.cpp envelope_fits.cpp degradation.cpp
  hb_gsi_model.cpp hidden_effects.cpp)
add_library(gbmlab::rockmass ALIAS gbmlab_rockmass)
target_include_directories(gbmlab_rockmass PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(gbmlab_rockmass PUBLIC cxx_std_20)
target_link_libraries(gbmlab_rockmass PUBLIC gbmlab::common gbmlab::fitting PRIVATE Eigen3::Eigen GSL::gsl gbmlab::warnings)
