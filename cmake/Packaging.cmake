# What `cmake --install` adds besides the targets' own rules (libmix/, tools/): the CMake
# package (find_package(mix CONFIG) -> mix::mix, mix::mix_static), mix.pc, the README;
# and the Debian package (cpack -G DEB). Tests: tests/install/.
include(CMakePackageConfigHelpers)

set(MIX_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mix)
install(EXPORT mixTargets NAMESPACE mix:: DESTINATION ${MIX_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mixConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/mixConfig.cmake INSTALL_DESTINATION ${MIX_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mixConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mixConfig.cmake ${PROJECT_BINARY_DIR}/mixConfigVersion.cmake
        DESTINATION ${MIX_CMAKE_DIR})

# mix.pc finds its prefix relative to itself (${pcfiledir}), so the prefix can move.
file(RELATIVE_PATH MIX_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/mix.pc.in ${PROJECT_BINARY_DIR}/mix.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/mix.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# cpack -G DEB: one package with the tool, its man page and the library for developers.
# Depends comes from dpkg-shlibdeps (dpkg-dev) on the packaged binaries; gnuplot draws the
# figures; the -dev packages are what find_package(mix) / pkg-config need to build against it.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mixtool)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "mixtool maintainers <maintainers@users.noreply.mixtool.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "asphalt mixture laboratory analysis: volumetrics, statistics, master curves, DEM")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "mixtool and libmix: volumetrics, blend checks, compaction curves and locking points,
master curves, ANOVA with Tukey groupings, correlation matrices, report tables and
figures, and a DEM engine predicting the gyratory compaction curve. The package also
holds the C++ library (shared and static), its headers, CMake package and pkg-config file.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libboost-dev, nlohmann-json3-dev, libgsl-dev, libfmt-dev, pkg-config")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# The Python module (install component `python`) is not in the package: it would tie the
# tool to one interpreter version and to python3-numpy. Everything else is `Unspecified`.
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};${PROJECT_NAME};Unspecified;/")
include(CPack)
