cmake_minimum_required(VERSION 3.25)
project(egress VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(EGRESS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EGRESS_BUILD_TESTS "Build the tests" ON)
option(EGRESS_BUILD_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)  # argument parsing: --help, repeated --set, typed errors

add_compile_options(-Wall -Wextra)
if(EGRESS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and commit, for --version and manifests. The commit is read only from a checkout
# whose top level is the source folder (sources unpacked inside another repository: "unknown").
execute_process(COMMAND git rev-parse --show-toplevel
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE EGRESS_GIT_TOPLEVEL
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(EGRESS_GIT_COMMIT "")
if(EGRESS_GIT_TOPLEVEL)
  file(REAL_PATH "${EGRESS_GIT_TOPLEVEL}" EGRESS_GIT_TOPLEVEL_REAL)
  file(REAL_PATH "${CMAKE_SOURCE_DIR}" EGRESS_SOURCE_DIR_REAL)
  if(EGRESS_GIT_TOPLEVEL_REAL STREQUAL EGRESS_SOURCE_DIR_REAL)
    execute_process(COMMAND git rev-parse --short=12 HEAD
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE EGRESS_GIT_COMMIT
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
endif()
if(NOT EGRESS_GIT_COMMIT)
  set(EGRESS_GIT_COMMIT "unknown")
endif()
configure_file(src/version.hpp.in ${CMAKE_BINARY_DIR}/generated/egress/version.hpp @ONLY)

# Layer libraries: model <- sim <- io <- study <- opt <- apps (NLopt only in opt). The physics core (model, sim) links only Eigen.
file(GLOB EGRESS_MODEL_SOURCES CONFIGURE_DEPENDS src/model/*.cpp)
add_library(egress_model STATIC ${EGRESS_MODEL_SOURCES})
target_include_directories(egress_model PUBLIC include)
target_link_libraries(egress_model PUBLIC Eigen3::Eigen)

file(GLOB EGRESS_SIM_SOURCES CONFIGURE_DEPENDS src/sim/*.cpp)
add_library(egress_sim STATIC ${EGRESS_SIM_SOURCES})
target_link_libraries(egress_sim PUBLIC egress_model)

file(GLOB EGRESS_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
add_library(egress_io STATIC ${EGRESS_IO_SOURCES})
target_include_directories(egress_io PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(egress_io PUBLIC egress_sim nlohmann_json::nlohmann_json)

file(GLOB EGRESS_STUDY_SOURCES CONFIGURE_DEPENDS src/study/*.cpp)
add_library(egress_study STATIC ${EGRESS_STUDY_SOURCES})
target_link_libraries(egress_study PUBLIC egress_io OpenMP::OpenMP_CXX)

file(GLOB EGRESS_OPT_SOURCES CONFIGURE_DEPENDS src/opt/*.cpp)
add_library(egress_opt STATIC ${EGRESS_OPT_SOURCES})
target_link_libraries(egress_opt PUBLIC egress_study PRIVATE NLopt::nlopt)

# Reports: PLplot (svg and pngcairo drivers) from Debian's libplplot-dev, plplot-driver-cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
file(GLOB EGRESS_REPORT_SOURCES CONFIGURE_DEPENDS src/report/*.cpp)
add_library(egress_report STATIC ${EGRESS_REPORT_SOURCES})
target_link_libraries(egress_report PUBLIC egress_study PRIVATE PkgConfig::PLPLOT)
target_compile_definitions(egress_report PRIVATE EGRESS_REPORT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # docs/validation.md

add_executable(egress-sim src/apps/egress_sim.cpp)
target_link_libraries(egress-sim PRIVATE egress_io CLI11::CLI11)

if(EXISTS ${CMAKE_SOURCE_DIR}/src/apps/egress_study.cpp)
  add_executable(egress-study src/apps/egress_study.cpp)
  target_link_libraries(egress-study PRIVATE egress_study CLI11::CLI11)
endif()

add_executable(egress-optimize src/apps/egress_optimize.cpp)
target_link_libraries(egress-optimize PRIVATE egress_opt CLI11::CLI11)

add_executable(egress-report src/apps/egress_report.cpp)
target_link_libraries(egress-report PRIVATE egress_report CLI11::CLI11)

if(EGRESS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EGRESS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer targets for the run and design loaders (clang only; scripts/fuzz.sh configures
# the instrumented build and runs them time-boxed).
option(EGRESS_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(EGRESS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
