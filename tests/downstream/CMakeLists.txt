# A project outside the egress tree that uses an installed egress through find_package. The test
# install.downstream (tests/downstream/run.cmake) installs the build into a temporary prefix,
# configures and builds this against it and runs egress_downstream.
cmake_minimum_required(VERSION 3.25)
project(egress_downstream LANGUAGES CXX)

find_package(egress 0.1 REQUIRED COMPONENTS report)
foreach(layer IN ITEMS model sim io study opt report)
  if(NOT TARGET egress::${layer})
    message(FATAL_ERROR "find_package(egress) did not define egress::${layer}")
  endif()
endforeach()

# No CMAKE_CXX_STANDARD here: the C++20 the headers need comes with egress::model.
add_executable(egress_downstream main.cpp)
target_link_libraries(egress_downstream PRIVATE egress::io)
target_compile_definitions(egress_downstream PRIVATE EGRESS_PACKAGE_VERSION="${egress_VERSION}")

# Links the optimiser and the report code, so that their private dependencies (NLopt, OpenMP,
# PLplot) must come with the installed targets.
add_executable(egress_downstream_link link.cpp)
target_link_libraries(egress_downstream_link PRIVATE egress::opt egress::report)

# Every installed header compiles on its own against the installed tree alone (one translation
# unit per header): a public header that needed an internal one, which is not installed, or that
# missed one of its own includes, fails here.
get_target_property(egress_include_dirs egress::model INTERFACE_INCLUDE_DIRECTORIES)
list(GET egress_include_dirs 0 egress_include_dir)
file(GLOB_RECURSE egress_headers RELATIVE ${egress_include_dir} ${egress_include_dir}/egress/*.hpp)
set(header_sources "")
foreach(header IN LISTS egress_headers)
  string(MAKE_C_IDENTIFIER "${header}" name)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/headers/${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n")
  list(APPEND header_sources ${source})
endforeach()
add_library(egress_downstream_headers OBJECT ${header_sources})
target_link_libraries(egress_downstream_headers PRIVATE egress::opt egress::report)
