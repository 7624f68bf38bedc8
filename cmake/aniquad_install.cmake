# Installs the libraries, headers and a CMake package so that find_package(aniquad) works.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
get_property(_libs GLOBAL PROPERTY ANIQUAD_LIBRARIES)
install(TARGETS ${_libs} EXPORT aniquadTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir mesher adapt io fe_bridge)
  install(DIRECTORY ${dir}/ DESTINATION include/aniquad/${dir} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT aniquadTargets NAMESPACE aniquad:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aniquad)
configure_package_config_file(cmake/aniquadConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/aniquadConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aniquad)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aniquadConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aniquadConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/aniquadConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aniquad)
