# The Python package `mixtool`: the pure-Python layer python/mixtool/ over the compiled
# extension _mixtool (pybind11). In the build tree the package is assembled in
# <build>/python/mixtool/ (PYTHONPATH=<build>/python); `cmake --install` puts it in
# <prefix>/${MIX_PYTHON_INSTALL_DIR}/mixtool.
if(NOT MIX_PYTHON_FOUND)
  message(FATAL_ERROR "MIX_BUILD_PYTHON is ON but pybind11 (pybind11-dev) or a Python 3 with NumPy and its headers "
                      "(python3-dev, python3-numpy) was not found; install them or configure with -DMIX_BUILD_PYTHON=OFF")
endif()

# The interpreter's platform site directory relative to its prefix: lib/python3/dist-packages
# for Debian's /usr/bin/python3, lib/python3.X/site-packages elsewhere.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.prefix)"
                OUTPUT_VARIABLE _mix_python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
file(RELATIVE_PATH _mix_site ${_mix_python_prefix} ${Python3_SITEARCH})
if(_mix_site MATCHES "^\\.\\.")
  set(_mix_site lib/python3/dist-packages)
endif()
set(MIX_PYTHON_INSTALL_DIR ${_mix_site} CACHE STRING "Install directory of the Python package, relative to the prefix")

set(MIX_PYTHON_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/mixtool)
pybind11_add_module(_mixtool MODULE NO_EXTRAS
  src/module.cpp src/stats.cpp src/materials.cpp src/compaction.cpp src/mastercurve.cpp src/dem.cpp)
target_link_libraries(_mixtool PRIVATE mix_stats mix_volumetrics mix_gradation mix_compaction mix_mastercurve
                                       mix_dem mix_fit mix_io fmt::fmt Eigen3::Eigen)
target_compile_definitions(_mixtool PRIVATE MIX_VERSION="${PROJECT_VERSION}")
set_target_properties(_mixtool PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MIX_PYTHON_PACKAGE})

# The pure-Python files, copied next to the extension (re-copied when they change).
file(GLOB MIX_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mixtool/*.py)
foreach(src IN LISTS MIX_PYTHON_SOURCES)
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${MIX_PYTHON_PACKAGE}/${name} COPYONLY)
endforeach()

install(TARGETS _mixtool LIBRARY DESTINATION ${MIX_PYTHON_INSTALL_DIR}/mixtool COMPONENT python)
install(FILES ${MIX_PYTHON_SOURCES} DESTINATION ${MIX_PYTHON_INSTALL_DIR}/mixtool COMPONENT python)

if(MIX_BUILD_TESTS)
  # Each binding against the CLI's JSON on the same shipped dataset, errors, the GIL.
  add_test(NAME python_bindings
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_bindings PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MIXTOOL_CLI=$<TARGET_FILE:mixtool>")
  # The package as `cmake --install` lays it out, imported from a scratch prefix.
  add_test(NAME python_install
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DSITE=${MIX_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(python_install PROPERTIES TIMEOUT 120 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
