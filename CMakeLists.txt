cmake_minimum_required(VERSION 3.25)
project(egress VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(EGRESS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EGRESS_WERROR "Treat compiler warnings as errors (on in CI: scripts/test.sh)" OFF)
option(EGRESS_BUILD_TESTS "Build the tests" ON)
option(EGRESS_BUILD_BENCH "Build the benchmarks" ON)
# The programs link libstdc++ and libgcc statically: a process then spends ~0.6 ms less in the
# dynamic loader (relocating libstdc++'s symbols; measured on egress-sim's default run, 9.4 ->
# 8.8 ms wall), for ~1.5 MB more per program. The libraries and the Python module are unchanged.
option(EGRESS_STATIC_CXX_RUNTIME "Link the programs' C++ runtime statically (GCC; not with sanitizers)" ON)
option(EGRESS_BUILD_PYTHON "Build the Python module egress (python/; needs pybind11-dev, python3-dev)" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)  # argument parsing: --help, repeated --set, typed errors
# Reports: PLplot (svg and pngcairo drivers) from Debian's libplplot-dev, plplot-driver-cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
# The Python module (python/): on when pybind11 and the interpreter's headers are found. The
# interpreter is Debian's /usr/bin/python3 unless -DPython_EXECUTABLE says otherwise (its
# numpy, pandas and pytest are the Debian packages scripts/setup.sh installs).
if(EGRESS_BUILD_PYTHON AND EGRESS_SANITIZE)
  # An instrumented extension cannot load into an uninstrumented interpreter.
  message(STATUS "egress: EGRESS_SANITIZE: the Python module is not built")
  set(EGRESS_BUILD_PYTHON OFF)
endif()
if(EGRESS_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "egress: no pybind11 or Python headers: the Python module is not built")
    set(EGRESS_BUILD_PYTHON OFF)
  endif()
endif()

add_compile_options(-Wall -Wextra)
# EGRESS_WERROR: -Werror on every target defined below (CMake's COMPILE_WARNING_AS_ERROR;
# `cmake --compile-no-warning-as-error` overrides it for one configure).
set(CMAKE_COMPILE_WARNING_AS_ERROR ${EGRESS_WERROR})
if(EGRESS_SANITIZE)
  set(EGRESS_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${EGRESS_SANITIZE_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

# Version and commit, for --version and manifests. The commit is read only from a checkout
# whose top level is the source folder (sources unpacked inside another repository: "unknown").
execute_process(COMMAND git rev-parse --show-toplevel
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE EGRESS_GIT_TOPLEVEL
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(EGRESS_GIT_COMMIT "")
if(EGRESS_GIT_TOPLEVEL)
  file(REAL_PATH "${EGRESS_GIT_TOPLEVEL}" EGRESS_GIT_TOPLEVEL_REAL)
  file(REAL_PATH "${PROJECT_SOURCE_DIR}" EGRESS_SOURCE_DIR_REAL)
  if(EGRESS_GIT_TOPLEVEL_REAL STREQUAL EGRESS_SOURCE_DIR_REAL)
    execute_process(COMMAND git rev-parse --short=12 HEAD
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE EGRESS_GIT_COMMIT
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    # A commit or checkout re-runs the configure step at the next build, so that the recorded
    # commit is the one built (HEAD, and the branch's ref when it is a loose file).
    execute_process(COMMAND git rev-parse --git-path HEAD
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE egress_head_file
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    execute_process(COMMAND git symbolic-ref -q HEAD
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE egress_head_ref
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    set(egress_git_files ${egress_head_file})
    if(egress_head_ref)
      execute_process(COMMAND git rev-parse --git-path ${egress_head_ref}
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE egress_ref_file
        OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      list(APPEND egress_git_files ${egress_ref_file})
    endif()
    foreach(f IN LISTS egress_git_files)
      get_filename_component(f "${f}" ABSOLUTE BASE_DIR "${PROJECT_SOURCE_DIR}")
      if(EXISTS "${f}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${f}")
      endif()
    endforeach()
  endif()
endif()
if(NOT EGRESS_GIT_COMMIT)
  set(EGRESS_GIT_COMMIT "unknown")
endif()
configure_file(src/version.hpp.in ${PROJECT_BINARY_DIR}/generated/egress/version.hpp @ONLY)

# Layer libraries: model <- sim <- io <- study <- opt, study <- report; the programs on top.
# Each layer is the static library egress_<layer> built from every src/<layer>/*.cpp, with the
# alias egress::<layer> (the name it is exported under). Dependencies are PRIVATE unless a public
# header of the layer includes them:
#   model  std only
#   sim    Eigen (private, header-only: not needed by users of the installed library)
#   io     nlohmann-json (public: load.hpp, output.hpp, ... take and return nlohmann::json)
#   study  OpenMP (private: the run loop)
#   opt    NLopt, OpenMP (private)
#   report PLplot (private)
# tests/layering checks that no layer includes what it must not (docs/library.md).
# Headers: the public ones (what another program uses: run inputs, simulate, results, loading,
# the study, optimiser and report entry points) are in include/egress/<layer>/ and installed;
# the internal ones live next to their sources, src/<layer>/*.hpp, included as
# "<layer>/name.hpp" through src/, a PRIVATE include directory of the layers, the programs,
# the tests and the benchmarks (never exported, never installed). docs/library.md lists them.
function(egress_add_layer layer)
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*.cpp)
  add_library(egress_${layer} STATIC ${srcs})
  add_library(egress::${layer} ALIAS egress_${layer})
  set_target_properties(egress_${layer} PROPERTIES EXPORT_NAME ${layer})
  target_include_directories(egress_${layer} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  if(EGRESS_BUILD_PYTHON)
    # Linked into the Python extension too: position-independent code (Debian's GCC makes PIE
    # executables, the same kind of code), without semantic interposition so that calls
    # inside a layer still inline as in an executable.
    set_target_properties(egress_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(egress_${layer} PRIVATE -fno-semantic-interposition)
  endif()
endfunction()

egress_add_layer(model)
target_include_directories(egress_model PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(egress_model PUBLIC cxx_std_20)
# The physics core never reads errno: without it sqrt is one instruction (and vectorises, as in
# the rut sweep) and sin/cos of one angle are one sincos. Results are unchanged (IEEE results
# do not depend on errno); no -ffast-math, which would. -fno-trapping-math: the core installs no
# floating-point trap handlers, and without the flag GCC keeps a branch for every std::max whose
# comparison could trap, which stops the quadrature loop (with its inline exp) from vectorising;
# every result is the same IEEE value with or without it.
target_compile_options(egress_model PRIVATE -fno-math-errno -fno-trapping-math)
if(EGRESS_SANITIZE)
  # Instrumented static libraries need the sanitizer runtimes in whatever links them.
  target_link_options(egress_model INTERFACE -fsanitize=address,undefined)
endif()

egress_add_layer(sim)
# $<BUILD_INTERFACE:...>: Eigen is header-only and private, so the installed egress::sim does not
# ask its users for it.
target_link_libraries(egress_sim PUBLIC egress_model PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
target_compile_options(egress_sim PRIVATE -fno-math-errno)  # as egress_model

egress_add_layer(io)
target_link_libraries(egress_io PUBLIC egress_sim nlohmann_json::nlohmann_json)

egress_add_layer(study)
target_link_libraries(egress_study PUBLIC egress_io PRIVATE OpenMP::OpenMP_CXX)

egress_add_layer(opt)
target_link_libraries(egress_opt PUBLIC egress_study PRIVATE NLopt::nlopt OpenMP::OpenMP_CXX)

egress_add_layer(report)
target_link_libraries(egress_report PUBLIC egress_study PRIVATE PkgConfig::PLPLOT)
target_compile_definitions(egress_report PRIVATE EGRESS_REPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # docs/validation.md

add_executable(egress-sim src/apps/egress_sim.cpp)
target_link_libraries(egress-sim PRIVATE egress_io CLI11::CLI11)

add_executable(egress-study src/apps/egress_study.cpp)
target_link_libraries(egress-study PRIVATE egress_study CLI11::CLI11)

add_executable(egress-optimize src/apps/egress_optimize.cpp)
target_link_libraries(egress-optimize PRIVATE egress_opt CLI11::CLI11)

add_executable(egress-report src/apps/egress_report.cpp)
target_link_libraries(egress-report PRIVATE egress_report CLI11::CLI11)

set(EGRESS_PROGRAMS egress-sim egress-study egress-optimize egress-report)
foreach(program IN LISTS EGRESS_PROGRAMS)
  target_include_directories(${program} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  if(EGRESS_STATIC_CXX_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT EGRESS_SANITIZE)
    target_link_options(${program} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endforeach()
include(cmake/EgressInstall.cmake)

# tools/: the generator of the optimiser figures quoted in README.md and docs/optimize.md
# (scripts/optimize-page.sh; CI checks them). Not installed.
add_executable(optimize-page tools/optimize_page.cpp)
target_link_libraries(optimize-page PRIVATE egress_study)
target_include_directories(optimize-page PRIVATE ${PROJECT_SOURCE_DIR}/src)

if(EGRESS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(EGRESS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EGRESS_BUILD_BENCH)
  add_subdirectory(bench)
  target_include_directories(egress_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)  # internal headers
endif()

# libFuzzer targets for the run and design loaders (clang only; scripts/fuzz.sh configures
# the instrumented build and runs them time-boxed).
option(EGRESS_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(EGRESS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
