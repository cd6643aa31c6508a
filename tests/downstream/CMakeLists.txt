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
