# `cmake --install` of qlcc: the executable and a CMake package, so that a
# firmware build can find_package(qlcc) and call qlcc_add_controller()
# (qlccAddController.cmake), which runs qlcc at build time. Only the
# executable is exported: it links the stage libraries statically, and the C
# it emits needs nothing from this tree (qlcc_fixed.h is written beside it),
# so neither the libraries nor runtime/ are installed.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The installed qlcc keeps the RPATH to the reference BLAS and LAPACK
# (Dependencies.cmake): it is a link option, and the install step rewrites
# only the part of the RPATH that CMake added itself (the test cmake_package
# checks which libraries the installed qlcc loads).
install(TARGETS qlcc EXPORT qlccTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(QLCC_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/qlcc)
install(EXPORT qlccTargets NAMESPACE qlcc:: DESTINATION ${QLCC_PACKAGE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/qlccConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/qlccConfig.cmake INSTALL_DESTINATION ${QLCC_PACKAGE_DIR})
# ARCH_INDEPENDENT: qlcc is a host tool, and the builds that use it are
# mostly cross builds for a 32-bit target, which the default check of the
# pointer size would turn away. SameMinorVersion: before 1.0, a minor
# version may change the spec language or the emitted API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/qlccConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/package/qlccConfig.cmake ${PROJECT_BINARY_DIR}/package/qlccConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/qlccAddController.cmake ${PROJECT_SOURCE_DIR}/cmake/qlccForcedCompile.cmake
        DESTINATION ${QLCC_PACKAGE_DIR})
