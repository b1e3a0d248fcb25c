# The library as a CMake package (docs/LIBRARY.md):
#   cmake --install build --prefix /opt/volskin
#   find_package(volskin CONFIG REQUIRED)   # with CMAKE_PREFIX_PATH=/opt/volskin
#   target_link_libraries(app PRIVATE volskin::volskin)
# Installs the static library, the public headers (lib/include/volskin plus the
# generated volskin/version.h), volskinConfig.cmake, its version file and the
# exported target; the CLI too when it is built.
include(CMakePackageConfigHelpers)
set(VOLSKIN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/volskin)

install(TARGETS volskin EXPORT volskinTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/volskin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${VOLSKIN_GENERATED_INCLUDE}/volskin/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/volskin)
install(EXPORT volskinTargets NAMESPACE volskin:: DESTINATION ${VOLSKIN_INSTALL_CMAKEDIR})
if(TARGET volskin_cli)
  install(TARGETS volskin_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/volskinConfig.cmake.in
  ${PROJECT_BINARY_DIR}/volskinConfig.cmake INSTALL_DESTINATION ${VOLSKIN_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/volskinConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/volskinConfig.cmake ${PROJECT_BINARY_DIR}/volskinConfigVersion.cmake
        DESTINATION ${VOLSKIN_INSTALL_CMAKEDIR})
