find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer folder; every test_*.cpp in it is compiled in.
function(egress_test_dir dir lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  if(srcs)
    add_executable(test_${dir} ${srcs})
    target_link_libraries(test_${dir} PRIVATE ${lib} GTest::gtest_main)
    target_include_directories(test_${dir} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_compile_definitions(test_${dir} PRIVATE
      EGRESS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      EGRESS_SIM_EXE="$<TARGET_FILE:egress-sim>"
      EGRESS_STUDY_EXE="${CMAKE_BINARY_DIR}/egress-study"
      EGRESS_OPTIMIZE_EXE="${CMAKE_BINARY_DIR}/egress-optimize")
    gtest_discover_tests(test_${dir} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
      DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

egress_test_dir(model egress_model)
egress_test_dir(sim egress_sim)
egress_test_dir(io egress_io)
egress_test_dir(validation egress_io)
egress_test_dir(cli egress_io)
egress_test_dir(study egress_study)
egress_test_dir(opt egress_opt)
find_package(PNG REQUIRED)  # decoding the browser screenshot
egress_test_dir(report "egress_report;PNG::PNG")
