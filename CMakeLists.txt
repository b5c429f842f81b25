cmake_minimum_required(VERSION 3.22)
project(mixtool VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Everything position-independent: libmix.so and the Python module are built from the same objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(MIX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MIX_BUILD_TESTS "Build the Catch2 test suite" ON)
option(MIX_BUILD_BENCH "Build the benchmarks" ON)
# The module libraries are static; position-independent so that the Python extension can link them.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(MIX_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; the fuzz preset)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(MIX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MIX_BUILD_FUZZ)
  # Coverage instrumentation everywhere; the fuzz_* executables link libFuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(toml11 3 REQUIRED)  # the project file of `mixtool report` (libtoml11-dev)
# The Python module (python/): on by default when pybind11 and a Python 3 with NumPy are found.
include(python/detect.cmake)
option(MIX_BUILD_PYTHON "Build the Python module mixtool (pybind11)" ${MIX_PYTHON_DEFAULT})

include(GNUInstallDirs)
add_subdirectory(libmix)
add_subdirectory(tools)
include(cmake/Packaging.cmake)  # find_package(mix) files, mix.pc, cpack -G DEB
if(MIX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MIX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MIX_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Everything `cmake --install` installs (the `report` build preset builds this, no tests or benches).
add_custom_target(installable)
add_dependencies(installable mixtool mix mix_static mixtool_man)
if(TARGET _mixtool)
  add_dependencies(installable _mixtool)
endif()
if(MIX_BUILD_FUZZ OR MIX_BUILD_TESTS)
  add_subdirectory(fuzz)  # libFuzzer targets, or their replay tests in the suite
endif()
