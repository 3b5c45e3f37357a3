# gbmlab: a 2D grain-based DEM virtual rock lab and a Hoek-Brown/GSI rock-mass library.
# One library target per folder; the folder list is the architecture:
#   common <- dem/engine <- dem/lab ;  common <- fitting <- rockmass <- reports ;  ensemble ;  all <- app
cmake_minimum_required(VERSION 3.25)
project(gbmlab VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GBMLAB_TESTS "Build the doctest suites" ${PROJECT_IS_TOP_LEVEL})
option(GBMLAB_BENCH "Build bench/" ${PROJECT_IS_TOP_LEVEL})
option(GBMLAB_WERROR "Treat warnings as errors" OFF)
option(GBMLAB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(gbmlab_warnings)

find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)

add_subdirectory(common)
add_subdirectory(dem)
add_subdirectory(ensemble)
add_subdirectory(fitting)
add_subdirectory(rockmass)
add_subdirectory(reports)
add_subdirectory(app)

if(GBMLAB_TESTS)
  find_package(doctest REQUIRED)
  include(gbmlab_add_test)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GBMLAB_BENCH)
  add_subdirectory(bench)
endif()
