file(GLOB MIXTOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# version.cpp: the version and the commit, regenerated at every build (not only at
# configure time) so that `mixtool --version` names the commit actually built.
find_package(Git QUIET)
set(MIXTOOL_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(mixtool_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${MIXTOOL_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${MIXTOOL_VERSION_CPP}
  VERBATIM)

add_executable(mixtool ${MIXTOOL_SOURCES} ${MIXTOOL_VERSION_CPP})
add_dependencies(mixtool mixtool_version)
# libmix linked statically: the binary runs from the build tree, an installed prefix
# or the .deb without an RPATH or libmix.so on the loader's path.
target_link_libraries(mixtool PRIVATE mix_static CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(mixtool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# MPI (optional, Debian libopenmpi-dev): `mpirun -np N mixtool design ...` distributes the
# DEM tasks (tools/task_mpi.cpp). Found -> built, unless -DMIX_WITH_MPI=OFF.
option(MIX_WITH_MPI "Build mixtool with MPI task distribution when MPI is found" ON)
if(MIX_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MIX_WITH_MPI AND MPI_CXX_FOUND)
  target_link_libraries(mixtool PRIVATE MPI::MPI_CXX)
  target_compile_definitions(mixtool PRIVATE MIXTOOL_HAVE_MPI=1)
  message(STATUS "mixtool: MPI task distribution (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "mixtool: no MPI (install libopenmpi-dev for mpirun/srun runs of mixtool design)")
endif()
install(TARGETS mixtool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The man page, from `mixtool --help` (help2man).
find_program(HELP2MAN_EXECUTABLE help2man)
if(HELP2MAN_EXECUTABLE)
  set(MIXTOOL_MAN ${CMAKE_CURRENT_BINARY_DIR}/mixtool.1.gz)
  add_custom_command(OUTPUT ${MIXTOOL_MAN}
    COMMAND ${HELP2MAN_EXECUTABLE} --no-info --version-string=${PROJECT_VERSION}
            "--name=asphalt mixture laboratory analysis" --output=mixtool.1 $<TARGET_FILE:mixtool>
    COMMAND gzip -9nf mixtool.1
    DEPENDS mixtool
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "Generating the mixtool(1) man page with help2man"
    VERBATIM)
  add_custom_target(mixtool_man ALL DEPENDS ${MIXTOOL_MAN})
  install(FILES ${MIXTOOL_MAN} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found: no mixtool(1) man page (Debian package help2man)")
  add_custom_target(mixtool_man)
endif()
