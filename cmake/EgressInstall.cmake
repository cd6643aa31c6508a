# Install rules and the CMake package `egress` (docs/library.md):
#   lib/libegress_<layer>.a          the layer libraries, exported as egress::<layer>
#   include/egress/...               the headers (and the generated egress/version.hpp)
#   lib/cmake/egress/                egressConfig.cmake, egressConfigVersion.cmake, the targets
#   bin/egress-{sim,study,optimize,report}
#   share/egress/studies/            the bundled input files (vehicles, soils, banks, runs, ...)
#   share/doc/egress/                README.md and docs/
# egress::report is the component `report` (it needs PLplot at link time); the other layers are
# always there. tests/downstream builds a program against an installed tree.
include(CMakePackageConfigHelpers)

set(EGRESS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/egress)

install(TARGETS egress_model egress_sim egress_io egress_study egress_opt
  EXPORT egressTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS egress_report
  EXPORT egressReportTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${EGRESS_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Headers: everything under include/egress (a header moved next to its sources is not installed).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/egress DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/egress/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/egress)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/studies/ DESTINATION ${CMAKE_INSTALL_DATADIR}/egress/studies)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
  PATTERN "status.md" EXCLUDE)

install(EXPORT egressTargets NAMESPACE egress:: DESTINATION ${EGRESS_INSTALL_CMAKEDIR})
install(EXPORT egressReportTargets NAMESPACE egress:: DESTINATION ${EGRESS_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/egressConfig.cmake.in
  ${PROJECT_BINARY_DIR}/egressConfig.cmake INSTALL_DESTINATION ${EGRESS_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API, so find_package(egress 0.1) accepts 0.1.* only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/egressConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/egressConfig.cmake ${PROJECT_BINARY_DIR}/egressConfigVersion.cmake
  DESTINATION ${EGRESS_INSTALL_CMAKEDIR})
