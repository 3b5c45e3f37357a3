gbmlab_add_test(common SOURCES common/csv_test.cpp common/output_files_test.cpp common/cores_test.cpp)
gbmlab_add_test(ensemble SOURCES ensemble/runner_test.cpp LINK gbmlab::common)
gbmlab_add_test(fitting SOURCES fitting/least_squares_test.cpp fitting/roots_test.cpp fitting/discrepancy_test.cpp fitting/power_test.cpp
  fitting/surrogate_test.cpp)
gbmlab_add_test(rockmass SOURCES
  rockmass/hoek_brown_test.cpp rockmass/reference_test.cpp rockmass/paper_numbers_test.cpp
  rockmass/mohr_coulomb_test.cpp rockmass/patton_test.cpp rockmass/lab_data_test.cpp
  rockmass/envelope_fits_test.cpp rockmass/degradation_test.cpp rockmass/diagnose_test.cpp rockmass/hoek_brown_3d_test.cpp
  LABELS physics)
gbmlab_add_test(reports SOURCES reports/degradation_report_test.cpp reports/dem_table3_test.cpp)
# The CLI end to end: runs the built gbmlab binary as a user would.
gbmlab_add_test(app SOURCES app/cli_test.cpp app/bad_inputs_test.cpp LINK nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus LABELS cli)
add_dependencies(gbmlab_app_tests gbmlab)
gbmlab_add_test(dem_engine SOURCES
  dem/laws_test.cpp dem/bond_lanes_test.cpp dem/integrate_test.cpp dem/two_body_test.cpp dem/dynamics_test.cpp dem/lattice_test.cpp dem/determinism_test.cpp
  dem/scene_test.cpp dem/rough_joint_test.cpp dem/broad_phase_test.cpp
  LINK gbmlab::dem_lab Eigen3::Eigen OpenMP::OpenMP_CXX LABELS physics)
gbmlab_add_test(dem_lab SOURCES dem/lab_test.cpp dem/golden_test.cpp LABELS physics)
gbmlab_add_test(calibration SOURCES calibration/calibration_test.cpp LABELS physics)
gbmlab_add_test(dem_diagnosis SOURCES dem_diagnosis/dem_gbm_test.cpp LINK gbmlab::reports gbmlab::dem_lab LABELS physics)
