# The installable package: jointly::core, jointly::robots, jointly::fitness and jointly::evolve,
# their public headers, the `jointly` executable, the built-in robots and the presets, and
# jointlyConfig.cmake, which finds their dependencies again (cmake/jointlyConfig.cmake.in).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(JOINTLY_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/jointly)

# jointly_public_library(TARGET NAME INCLUDE_DIR): TARGET is exported as jointly::NAME (also its
# alias in this build), with the headers of INCLUDE_DIR as its public interface.
function(jointly_public_library target name include_dir)
  add_library(jointly::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${include_dir}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS ${target} EXPORT jointlyTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${include_dir}/jointly DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

function(jointly_install_package)
  install(TARGETS jointly RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/hrp2 DESTINATION ${CMAKE_INSTALL_DATADIR}/jointly/robots)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/runs/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/jointly/configs)
  install(EXPORT jointlyTargets NAMESPACE jointly:: DESTINATION ${JOINTLY_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/jointlyConfig.cmake.in
    ${PROJECT_BINARY_DIR}/jointlyConfig.cmake INSTALL_DESTINATION ${JOINTLY_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/jointlyConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/jointlyConfig.cmake ${PROJECT_BINARY_DIR}/jointlyConfigVersion.cmake
    DESTINATION ${JOINTLY_INSTALL_CMAKEDIR})
endfunction()
