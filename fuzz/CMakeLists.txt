# libFuzzer targets. Configure with clang and coverage instrumentation of every library, e.g.
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DEGRESS_BUILD_FUZZ=ON \
#     -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" \
#     -DEGRESS_BUILD_TESTS=OFF -DEGRESS_BUILD_BENCH=OFF
# (scripts/fuzz.sh does this and runs both targets for a fixed time).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "EGRESS_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
foreach(target fuzz_run_loader fuzz_design_loader)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE egress_study)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)  # internal headers
  target_compile_definitions(${target} PRIVATE EGRESS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
