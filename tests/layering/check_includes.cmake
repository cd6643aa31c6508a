# Test layering.includes: no source or header of a layer includes what the layer must not.
#   cmake -DROOT=<source dir> -P check_includes.cmake          scans the project
#   cmake -DSELF_TEST_DIR=<dir> -P check_includes.cmake        plants violations in <dir>, checks
#                                                               that exactly those are found
# A layer's files: src/<layer>/** and include/egress/<layer>/** (*.cpp, *.hpp, *.h, *.cc, *.ipp).
# Only `#include` and `#pragma omp` lines are read; the include name is compared in lower case.
# The rules (docs/library.md; dependencies point inward):
#   model, sim  no JSON (nlohmann), CSV, OpenMP (omp.h, #pragma omp), NLopt, PLplot, CLI11,
#               <filesystem>, <fstream>, no header of a layer above
#   io          no OpenMP, NLopt, PLplot, CLI11, no study/opt/report header
#   study       no NLopt, PLplot, CLI11, no opt/report header
#   opt         no PLplot, CLI11, no report header
#   report      no NLopt, CLI11, no opt header
#   apps        anything
# and a public header (include/egress/**) includes no internal one: its quoted includes all start
# with "egress/" (internal headers are src/<layer>/*.hpp, included as "<layer>/name.hpp", and
# are not installed: a public header including one would not compile for a downstream user).
# A header of a layer is named "egress/<layer>/..." (public) or "<layer>/..." (internal).
# nlohmann-json's headers are in a system include directory (/usr/include), so the compiler
# would accept <nlohmann/json.hpp> in a model file: this scan is what rejects it.
cmake_minimum_required(VERSION 3.25)

set(rule_json "^nlohmann/")
set(rule_csv "csv")
set(rule_omp "^omp\\.h$")
set(rule_nlopt "^nlopt")
set(rule_plplot "plplot")
set(rule_cli11 "^cli/")
set(rule_filesystem "^filesystem$")
set(rule_fstream "^fstream$")
set(rule_above_model "^(egress/)?(sim|io|study|opt|report)/")
set(rule_above_sim "^(egress/)?(io|study|opt|report)/")
set(rule_above_io "^(egress/)?(study|opt|report)/")
set(rule_above_study "^(egress/)?(opt|report)/")
set(rule_above_opt "^(egress/)?report/")
set(rule_beside_report "^(egress/)?opt/")

set(layers model sim io study opt report)
set(rules_model json csv omp nlopt plplot cli11 filesystem fstream above_model)
set(rules_sim json csv omp nlopt plplot cli11 filesystem fstream above_sim)
set(rules_io omp nlopt plplot cli11 above_io)
set(rules_study nlopt plplot cli11 above_study)
set(rules_opt plplot cli11 above_opt)
set(rules_report nlopt cli11 beside_report)
# Layers where `#pragma omp` is forbidden too.
set(no_pragma_omp model sim io)

# Sets <out> to the violations under <root>, each "<file relative to root>|<rule>|<line>".
function(scan_layers root out)
  set(found "")
  foreach(layer IN LISTS layers)
    set(files "")
    foreach(dir IN ITEMS "${root}/src/${layer}" "${root}/include/egress/${layer}")
      foreach(ext IN ITEMS cpp hpp h cc ipp)
        file(GLOB_RECURSE more "${dir}/*.${ext}")
        list(APPEND files ${more})
      endforeach()
    endforeach()
    list(SORT files)
    foreach(file IN LISTS files)
      file(RELATIVE_PATH rel "${root}" "${file}")
      string(REGEX MATCH "^include/egress/" public "${rel}")
      file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*(include|pragma)")
      foreach(line IN LISTS lines)
        if(line MATCHES "^[ \t]*#[ \t]*pragma[ \t]+omp")
          if(layer IN_LIST no_pragma_omp)
            list(APPEND found "${rel}|omp|${line}")
          endif()
          continue()
        endif()
        if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"]")
          continue()
        endif()
        string(TOLOWER "${CMAKE_MATCH_1}" name)
        if(public AND line MATCHES "\"" AND NOT name MATCHES "^egress/")
          list(APPEND found "${rel}|internal_in_public|${line}")
        endif()
        foreach(rule IN LISTS rules_${layer})
          if(name MATCHES "${rule_${rule}}")
            list(APPEND found "${rel}|${rule}|${line}")
          endif()
        endforeach()
      endforeach()
    endforeach()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

# Drops the line text: "<file>|<rule>".
function(violation_keys out)
  set(keys "")
  foreach(v IN LISTS ARGN)
    string(REGEX MATCH "^[^|]*\\|[^|]*" key "${v}")
    list(APPEND keys "${key}")
  endforeach()
  list(SORT keys)
  set(${out} "${keys}" PARENT_SCOPE)
endfunction()

if(DEFINED SELF_TEST_DIR)
  file(REMOVE_RECURSE "${SELF_TEST_DIR}")
  # Each planted file and the violations it must produce ("" for none).
  set(plant_src/model/bad_json.cpp "#include <nlohmann/json.hpp>\n")
  set(plant_src/model/clean.cpp "#include <cmath>\n#include \"egress/model/params.hpp\"\n// #include <nlohmann/json.hpp>\n#include <vector>\n")
  set(plant_include/egress/model/bad.hpp "#pragma once\n#include <nlopt.hpp>\n")
  set(plant_src/sim/bad_omp.cpp "#include <cmath>\n  #  include   <omp.h>\n")
  set(plant_src/sim/bad_pragma.cpp "void f() {\n#pragma omp parallel for\n  for (;;) {}\n}\n")
  set(plant_src/sim/bad_csv.cpp "#include \"study/csv.hpp\"\n")
  set(plant_src/sim/bad_files.cpp "#include <filesystem>\n#include<fstream>\n")
  set(plant_src/sim/bad_plot.cpp "#include <plplot/plplot.h>\n#include <CLI/CLI.hpp>\n")
  set(plant_src/sim/clean.cpp "#include <Eigen/Dense>\n#include \"model/bank.hpp\"\n#include \"egress/model/params.hpp\"\n#pragma once\n")
  set(plant_src/sim/bad_internal_up.cpp "#include \"io/validate.hpp\"\n")
  set(plant_include/egress/io/bad_public.hpp "#pragma once\n#include \"io/validate.hpp\"\n#include <vector>\n")
  set(plant_include/egress/study/clean.hpp "#pragma once\n#include \"egress/io/load.hpp\"\n#include <nlohmann/json.hpp>\n")
  set(plant_src/io/clean.cpp "#include <nlohmann/json.hpp>\n#include <filesystem>\n#include <fstream>\n")
  set(plant_src/io/bad_omp.cpp "#include <omp.h>\n")
  set(plant_src/io/bad_up.cpp "#include \"egress/study/runner.hpp\"\n")
  set(plant_src/study/clean.cpp "#include <omp.h>\n#pragma omp parallel\n")
  set(plant_src/study/internal/bad.hpp "#include <nlopt.hpp>\n")
  set(plant_src/study/sub/bad.cc "#include \"egress/opt/search.hpp\"\n")
  set(plant_src/opt/clean.cpp "#include <nlopt.hpp>\n#include <omp.h>\n#include \"egress/study/runner.hpp\"\n")
  set(plant_src/report/bad.cpp "#include \"egress/opt/problem.hpp\"\n")
  set(plant_src/report/clean.cpp "#include <plplot/plplot.h>\n#include \"study/csv.hpp\"\n")
  set(plant_src/apps/clean.cpp "#include <nlopt.hpp>\n#include <CLI/CLI.hpp>\n")
  set(expected
    "include/egress/model/bad.hpp|nlopt"
    "src/model/bad_json.cpp|json"
    "src/sim/bad_omp.cpp|omp"
    "src/sim/bad_pragma.cpp|omp"
    "src/sim/bad_csv.cpp|csv"
    "src/sim/bad_csv.cpp|above_sim"
    "src/sim/bad_files.cpp|filesystem"
    "src/sim/bad_files.cpp|fstream"
    "src/sim/bad_plot.cpp|plplot"
    "src/sim/bad_plot.cpp|cli11"
    "src/io/bad_omp.cpp|omp"
    "src/io/bad_up.cpp|above_io"
    "src/study/internal/bad.hpp|nlopt"
    "src/study/sub/bad.cc|above_study"
    "src/report/bad.cpp|beside_report"
    "src/sim/bad_internal_up.cpp|above_sim"
    "include/egress/io/bad_public.hpp|internal_in_public")
  get_cmake_property(vars VARIABLES)
  foreach(var IN LISTS vars)
    if(var MATCHES "^plant_(.*)$")
      file(WRITE "${SELF_TEST_DIR}/${CMAKE_MATCH_1}" "${${var}}")
    endif()
  endforeach()
  scan_layers("${SELF_TEST_DIR}" found)
  violation_keys(found_keys ${found})
  list(SORT expected)
  if(NOT found_keys STREQUAL expected)
    list(JOIN found_keys "\n  " f)
    list(JOIN expected "\n  " e)
    message(FATAL_ERROR "layering self test: the scan found\n  ${f}\nbut the planted violations are\n  ${e}")
  endif()
  list(LENGTH expected n)
  message(STATUS "layering self test: the ${n} planted violations found, nothing else")
  return()
endif()

if(NOT DEFINED ROOT)
  message(FATAL_ERROR "check_includes.cmake: -DROOT=<source dir> or -DSELF_TEST_DIR=<dir>")
endif()
scan_layers("${ROOT}" found)
if(found)
  set(text "")
  foreach(v IN LISTS found)
    string(REPLACE "|" ": " v "${v}")
    string(APPEND text "  ${v}\n")
  endforeach()
  message(FATAL_ERROR "layering.includes: a layer includes what it must not (file: rule: line):\n${text}"
    "Rules: tests/layering/check_includes.cmake, docs/library.md.")
endif()
message(STATUS "layering.includes: every layer includes only what it may")
