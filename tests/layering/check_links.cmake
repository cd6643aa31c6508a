# Test layering.links: no layer's target links (directly or through another target) a library it
# must not use; the physics core (model, sim) is compiled without the include directories of
# those libraries, and model, sim and io without OpenMP's flags.
#   cmake -DFACTS=<build>/tests/layering_facts.cmake -P check_links.cmake
# FACTS is written by egress_write_layering_facts (cmake/EgressLayering.cmake).
#
# nlohmann-json's headers are in /usr/include on Debian, a directory every compile searches: a
# model or sim file could include <nlohmann/json.hpp> and still build. This test proves that the
# build does not hand the physics core the JSON target (its include directory list has no
# /usr/include from nlohmann_json); layering.includes is what rejects such an #include.
cmake_minimum_required(VERSION 3.25)
include(${FACTS})

set(json nlohmann_json::nlohmann_json)
set(omp OpenMP::OpenMP_CXX)
set(nlopt NLopt::nlopt)
set(plplot PkgConfig::PLPLOT)
set(cli CLI11::CLI11)
set(forbidden_egress_model ${json} ${omp} ${nlopt} ${plplot} ${cli}
  egress_sim egress_io egress_study egress_opt egress_report)
set(forbidden_egress_sim ${json} ${omp} ${nlopt} ${plplot} ${cli}
  egress_io egress_study egress_opt egress_report)
set(forbidden_egress_io ${omp} ${nlopt} ${plplot} ${cli} egress_study egress_opt egress_report)
set(forbidden_egress_study ${nlopt} ${plplot} ${cli} egress_opt egress_report)
set(forbidden_egress_opt ${plplot} ${cli} egress_report)
set(forbidden_egress_report ${nlopt} ${cli} egress_opt)
set(physics_core egress_model egress_sim)
# Compiled without OpenMP: -fopenmp would make `#pragma omp` live.
set(no_openmp egress_model egress_sim egress_io)

set(problems "")
foreach(layer IN ITEMS egress_model egress_sim egress_io egress_study egress_opt egress_report)
  if(NOT DEFINED EGRESS_LINKS_${layer})
    string(APPEND problems "${layer}: not in ${FACTS}\n")
    continue()
  endif()
  message(STATUS "${layer} links: ${EGRESS_LINKS_${layer}}")
  message(STATUS "${layer} include path: ${EGRESS_INCLUDES_${layer}}")
  foreach(dep IN LISTS forbidden_${layer})
    if(dep IN_LIST EGRESS_LINKS_${layer})
      string(APPEND problems "${layer} links ${dep}, which it must not\n")
    endif()
    # The physics core's include path holds no directory of a forbidden library at all, not even
    # a system one. (Not checked above the core: there nlohmann-json and NLopt share /usr/include.)
    if(layer IN_LIST physics_core)
      string(MAKE_C_IDENTIFIER ${dep} id)
      foreach(dir IN LISTS EGRESS_DEP_INCLUDES_${id})
        if(dir IN_LIST EGRESS_INCLUDES_${layer})
          string(APPEND problems "${layer} is compiled with ${dir} (from ${dep}) on its include path\n")
        endif()
      endforeach()
    endif()
  endforeach()
  if(layer IN_LIST no_openmp AND EGRESS_OPTIONS_${layer} MATCHES "openmp")
    string(APPEND problems "${layer} is compiled with OpenMP (${EGRESS_OPTIONS_${layer}})\n")
  endif()
endforeach()

# Say which forbidden headers only the include scan keeps out.
foreach(dep IN ITEMS ${json} ${nlopt} ${plplot})
  string(MAKE_C_IDENTIFIER ${dep} id)
  foreach(dir IN LISTS EGRESS_DEP_INCLUDES_${id})
    if(dir IN_LIST EGRESS_IMPLICIT_INCLUDES)
      message(STATUS "${dep}: headers in the system directory ${dir}, searched by every compile; "
        "layering.includes is what keeps them out of the layers that must not use them")
      break()
    endif()
  endforeach()
endforeach()

if(problems)
  message(FATAL_ERROR "layering.links:\n${problems}")
endif()
message(STATUS "layering.links: every layer links and sees only what it may")
