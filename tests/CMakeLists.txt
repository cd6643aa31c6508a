find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer folder; every test_*.cpp in it is compiled in.
#   egress_test_dir(<folder> <libraries> [PROGRAMS <program>...])
# A test that runs a program names it under PROGRAMS: the test gets its path as
# EGRESS_<NAME>_EXE ($<TARGET_FILE:...>; egress-sim -> EGRESS_SIM_EXE) and building the test
# builds the program.
function(egress_test_dir dir lib)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "PROGRAMS")
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${dir} ${srcs})
  target_link_libraries(test_${dir} PRIVATE ${lib} GTest::gtest_main)
  # support/: the test helpers; src/: the internal headers ("model/bank.hpp", ...).
  target_include_directories(test_${dir} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
    ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_${dir} PRIVATE EGRESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(program IN LISTS arg_PROGRAMS)
    string(REGEX REPLACE "^egress-" "" name ${program})
    string(TOUPPER ${name} name)
    target_compile_definitions(test_${dir} PRIVATE EGRESS_${name}_EXE="$<TARGET_FILE:${program}>")
    add_dependencies(test_${dir} ${program})
  endforeach()
  gtest_discover_tests(test_${dir} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

egress_test_dir(model egress_model)
egress_test_dir(sim egress_sim)
egress_test_dir(io egress_io)
egress_test_dir(validation egress_io)
egress_test_dir(cli egress_study PROGRAMS egress-sim egress-study egress-optimize)
egress_test_dir(study egress_study)
egress_test_dir(opt egress_opt)
find_package(PNG REQUIRED)  # decoding the browser screenshot
egress_test_dir(report "egress_report;PNG::PNG"
  PROGRAMS egress-sim egress-study egress-optimize)

# Layering (docs/library.md): what each layer includes, and what each layer's target links.
include(${PROJECT_SOURCE_DIR}/cmake/EgressLayering.cmake)
add_test(NAME layering.includes COMMAND ${CMAKE_COMMAND}
  -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)
add_test(NAME layering.includes_self_test COMMAND ${CMAKE_COMMAND}
  -DSELF_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/layering_self_test
  -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)
egress_write_layering_facts(${CMAKE_CURRENT_BINARY_DIR}/layering_facts.cmake
  egress_model egress_sim egress_io egress_study egress_opt egress_report)
add_test(NAME layering.links COMMAND ${CMAKE_COMMAND}
  -DFACTS=${CMAKE_CURRENT_BINARY_DIR}/layering_facts.cmake
  -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_links.cmake)

# The installed library used by another project through find_package(egress).
add_test(NAME install.downstream COMMAND ${CMAKE_COMMAND}
  -DEGRESS_BINARY_DIR=${PROJECT_BINARY_DIR} -DEGRESS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream -DBUILD_TYPE=$<CONFIG>
  -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
# Timeout: the downstream build compiles two files against the installed headers (about 20 s
# on the shared 2-core machine, several times that under the sanitizers).
set_tests_properties(install.downstream PROPERTIES TIMEOUT 600)

# The Python module (python/): pytest over tests/python, against the programs' outputs.
if(EGRESS_BUILD_PYTHON)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EGRESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};EGRESS_SIM=$<TARGET_FILE:egress-sim>;EGRESS_STUDY=$<TARGET_FILE:egress-study>;EGRESS_OPTIMIZE=$<TARGET_FILE:egress-optimize>;MPLBACKEND=Agg"
    TIMEOUT 600)
endif()

# Studies on a cluster (docs/study.md, "On a cluster"): scripts/slurm/submit-study.sh against a
# real one-node Slurm on localhost, and the documented GNU parallel lines. They fail, with a
# message, where slurm-wlm, munge or parallel are missing (scripts/setup.sh installs them).
add_test(NAME slurm.submit
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(slurm.submit PROPERTIES LABELS slurm TIMEOUT 900 RUN_SERIAL TRUE)
add_test(NAME parallel.shards
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_parallel.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(parallel.shards PROPERTIES LABELS parallel TIMEOUT 300)

# scripts/setup.sh's package sets (--runtime for scripts/run-default.sh, the default for the tests).
add_test(NAME setup.package_sets
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup/test_setup_sets.sh ${PROJECT_SOURCE_DIR})
