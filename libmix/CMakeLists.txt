# libmix is compiled once, one object library per subject (mix_io_objects,
# mix_stats_objects, ...). From those objects come
#   - one static library per subject (mix_io, mix_stats, mix_fit, ...) and the umbrella
#     `libmix`, so that a module and its tests build on their own;
#   - the installed library: `mix` (shared, libmix.so.MAJOR) and `mix_static` (libmix.a),
#     exported as mix::mix and mix::mix_static (cmake/mixConfig.cmake.in, cmake/mix.pc.in).
set(MIX_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(MIX_PRIVATE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # implementation headers, not installed
set(MIX_MODULES "")
set(MIX_OBJECT_LIBRARIES "")

# mix_module(NAME SOURCES... [DEPS targets...])
function(mix_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  set(existing "")
  foreach(s IN LISTS M_SOURCES)
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${s})
    list(APPEND existing ${found})
  endforeach()
  if(existing)
    add_library(mix_${name}_objects OBJECT ${existing})
    target_include_directories(mix_${name}_objects PUBLIC ${MIX_INCLUDE} PRIVATE ${MIX_PRIVATE_INCLUDE})
    target_link_libraries(mix_${name}_objects PUBLIC ${M_DEPS})
    add_library(mix_${name} STATIC $<TARGET_OBJECTS:mix_${name}_objects>)
    set(MIX_OBJECT_LIBRARIES ${MIX_OBJECT_LIBRARIES} mix_${name}_objects PARENT_SCOPE)
  else()
    add_library(mix_${name} INTERFACE)
  endif()
  get_target_property(kind mix_${name} TYPE)
  if(kind STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(mix_${name} INTERFACE ${MIX_INCLUDE})
    target_link_libraries(mix_${name} INTERFACE ${M_DEPS})
  else()
    target_include_directories(mix_${name} PUBLIC ${MIX_INCLUDE})
    target_link_libraries(mix_${name} PUBLIC ${M_DEPS})
  endif()
  set(MIX_MODULES ${MIX_MODULES} mix_${name} PARENT_SCOPE)
endfunction()

find_package(Threads REQUIRED)  # the CSV reader and Brown-Forsythe use std::thread on large inputs
# The numerical modules take plain data; their table adapters (io/gradation_table,
# io/mastercurve_table, io/volumetrics_table, io/compaction_table) live in mix_io.
mix_module(error)      # header only: mix/error.hpp (the error kinds and their exit codes)
mix_module(io          SOURCES src/io/*.cpp          DEPS fmt::fmt nlohmann_json::nlohmann_json Threads::Threads mix_stats
                                                          mix_gradation mix_mastercurve mix_volumetrics)
mix_module(stats       SOURCES src/stats/*.cpp       DEPS Boost::boost Eigen3::Eigen fmt::fmt Threads::Threads)
mix_module(fit         SOURCES src/fit.cpp           DEPS GSL::gsl Eigen3::Eigen Boost::boost fmt::fmt mix_stats)
mix_module(volumetrics SOURCES src/volumetrics.cpp   DEPS fmt::fmt)
mix_module(gradation   SOURCES src/gradation.cpp src/blend.cpp src/packing.cpp DEPS Boost::boost Eigen3::Eigen fmt::fmt)
mix_module(compaction  SOURCES src/compaction.cpp    DEPS mix_fit mix_volumetrics)
mix_module(mastercurve SOURCES src/mastercurve.cpp src/mastercurve_file.cpp DEPS mix_fit fmt::fmt nlohmann_json::nlohmann_json)
mix_module(dem         SOURCES src/dem/*.cpp         DEPS Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt mix_fit mix_gradation mix_tasks)
mix_module(tasks       SOURCES src/tasks/*.cpp       DEPS fmt::fmt)
mix_module(design      SOURCES src/design.cpp        DEPS mix_dem mix_compaction mix_volumetrics mix_gradation mix_tasks fmt::fmt)
mix_module(report      SOURCES src/report/*.cpp      DEPS toml11::toml11 mix_io mix_stats mix_fit mix_volumetrics mix_gradation mix_compaction mix_mastercurve mix_dem mix_design)
# mixtool report --xlsx (src/report/xlsx.cpp) needs libxlsxwriter (Debian libxlsxwriter-dev);
# without it the report is built as usual and --xlsx says that it is not available.
find_library(XLSXWRITER_LIBRARY xlsxwriter)
find_path(XLSXWRITER_INCLUDE_DIR xlsxwriter.h)
set(MIX_XLSXWRITER "")
if(XLSXWRITER_LIBRARY AND XLSXWRITER_INCLUDE_DIR)
  set(MIX_XLSXWRITER ${XLSXWRITER_LIBRARY})
  target_compile_definitions(mix_report_objects PRIVATE MIX_HAVE_XLSXWRITER)
  target_include_directories(mix_report_objects PRIVATE ${XLSXWRITER_INCLUDE_DIR})
  target_link_libraries(mix_report PUBLIC ${MIX_XLSXWRITER})
else()
  message(STATUS "libxlsxwriter not found: `mixtool report --xlsx` disabled (Debian package libxlsxwriter-dev)")
endif()

add_library(libmix INTERFACE)
target_link_libraries(libmix INTERFACE ${MIX_MODULES})
set(MIX_MODULES ${MIX_MODULES} PARENT_SCOPE)

# The installed library, from the same objects. The public headers include Eigen,
# Boost.Math and nlohmann/json (PUBLIC); GSL, fmt, OpenMP and threads are used inside.
set(MIX_ALL_OBJECTS "")
foreach(o IN LISTS MIX_OBJECT_LIBRARIES)
  list(APPEND MIX_ALL_OBJECTS $<TARGET_OBJECTS:${o}>)
endforeach()
add_library(mix SHARED ${MIX_ALL_OBJECTS})
add_library(mix_static STATIC ${MIX_ALL_OBJECTS})
foreach(t mix mix_static)
  target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${MIX_INCLUDE}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${t} PUBLIC cxx_std_20)
  target_link_libraries(${t} PUBLIC Eigen3::Eigen Boost::boost nlohmann_json::nlohmann_json
                             PRIVATE GSL::gsl fmt::fmt OpenMP::OpenMP_CXX Threads::Threads)
  if(MIX_XLSXWRITER)
    target_link_libraries(${t} PRIVATE ${MIX_XLSXWRITER})
  endif()
endforeach()
set_target_properties(mix PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(mix_static PROPERTIES OUTPUT_NAME mix)
add_library(mix::mix ALIAS mix)
add_library(mix::mix_static ALIAS mix_static)

install(TARGETS mix mix_static EXPORT mixTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Whatever public headers there are at build time; implementation headers live in src/.
install(DIRECTORY ${MIX_INCLUDE}/mix DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "detail" EXCLUDE)
