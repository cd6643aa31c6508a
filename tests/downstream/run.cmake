# Test install.downstream: installs the egress build into a fresh prefix, checks the installed
# tree, configures and builds tests/downstream against it with find_package(egress), runs the
# installed egress-sim on the installed default run and then egress_downstream on the same run.
# cmake -DEGRESS_BINARY_DIR=... -DEGRESS_SOURCE_DIR=... -DWORK_DIR=... -DBUILD_TYPE=...
#       -DCXX_COMPILER=... [-DCXX_LAUNCHER=...] -P run.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var IN ITEMS EGRESS_BINARY_DIR EGRESS_SOURCE_DIR WORK_DIR BUILD_TYPE CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run.cmake: -D${var}=... missing")
  endif()
endforeach()

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

run_step("cmake --install" ${CMAKE_COMMAND} --install ${EGRESS_BINARY_DIR} --prefix ${prefix})

# The installed tree: programs, the package files, the headers (with the generated version),
# the bundled studies.
set(expected
  bin/egress-sim bin/egress-study bin/egress-optimize bin/egress-report
  include/egress/version.hpp include/egress/sim/simulate.hpp include/egress/io/load.hpp
  share/egress/studies/run.json share/egress/studies/vehicles/m151.json)
foreach(f IN LISTS expected)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
# The installed headers are exactly the public ones (docs/library.md, "Public and internal
# headers"): an internal header (src/<layer>/*.hpp) is never installed, and a new public header
# is a decision to be written here and in docs/library.md.
set(public_headers
  io/errors.hpp io/load.hpp io/output.hpp io/sheet.hpp model/params.hpp opt/problem.hpp
  opt/search.hpp report/report.hpp sim/result.hpp sim/simulate.hpp study/batch.hpp
  study/design.hpp study/runner.hpp study/stop.hpp version.hpp)
file(GLOB_RECURSE installed_headers RELATIVE ${prefix}/include/egress ${prefix}/include/egress/*)
list(SORT installed_headers)
if(NOT installed_headers STREQUAL public_headers)
  message(FATAL_ERROR "installed headers: ${installed_headers}\nexpected the public ones: ${public_headers}")
endif()
file(GLOB_RECURSE configs ${prefix}/*/egressConfig.cmake ${prefix}/*/egressConfigVersion.cmake)
list(LENGTH configs n_configs)
if(NOT n_configs EQUAL 2)
  message(FATAL_ERROR "expected egressConfig.cmake and egressConfigVersion.cmake, found: ${configs}")
endif()

set(configure_args -S ${EGRESS_SOURCE_DIR}/tests/downstream -B ${build}
  -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
if(CXX_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
run_step("configure tests/downstream" ${CMAKE_COMMAND} ${configure_args})

# find_package found the installed package, and nothing of the source or build tree leaks in.
file(STRINGS ${build}/CMakeCache.txt egress_dir REGEX "^egress_DIR:")
string(REGEX REPLACE "^egress_DIR:[A-Z]+=" "" egress_dir "${egress_dir}")
cmake_path(IS_PREFIX prefix "${egress_dir}" NORMALIZE found_in_prefix)
if(NOT found_in_prefix)
  message(FATAL_ERROR "find_package(egress) used ${egress_dir}, not the package in ${prefix}")
endif()

run_step("build tests/downstream" ${CMAKE_COMMAND} --build ${build} -j2)
file(READ ${build}/compile_commands.json commands)
foreach(tree IN ITEMS "${EGRESS_SOURCE_DIR}/include" "${EGRESS_SOURCE_DIR}/src"
    "${EGRESS_BINARY_DIR}/generated")
  string(FIND "${commands}" "${tree}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the downstream build uses ${tree}, not only the installed tree")
  endif()
endforeach()

run_step("installed egress-sim" ${prefix}/bin/egress-sim ${prefix}/share/egress/studies/run.json
  --out ${WORK_DIR}/sim)
run_step("egress_downstream" ${build}/egress_downstream ${prefix}/share/egress/studies/run.json
  ${WORK_DIR}/sim/summary.json)
message(STATUS "${step_output}")
run_step("egress_downstream_link" ${build}/egress_downstream_link)
