find_package(Catch2 2 REQUIRED)
add_library(mix_catch_main OBJECT catch_main.cpp)
target_link_libraries(mix_catch_main PUBLIC Catch2::Catch2)
# GCC 12 under -fsanitize=address warns -Wmaybe-uninitialized inside libstdc++'s std::regex,
# which Catch2 uses (a false positive in system headers; the release build is clean).
if(MIX_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
  target_compile_options(mix_catch_main PRIVATE -Wno-maybe-uninitialized)
endif()

# One executable per test file: tests/<module>/<name>_test.cpp links mix_<module>,
# tests/<name>_test.cpp links mix_<name>. Files under tests/cli/ also get the
# mixtool path, since they drive the command line end to end.
file(GLOB_RECURSE MIX_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS MIX_TEST_SOURCES)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_test$" "" stem ${stem})
  get_filename_component(dir ${rel} DIRECTORY)
  if(dir STREQUAL "")
    set(module ${stem})
  else()
    string(REGEX REPLACE "/.*" "" module ${dir})
  endif()
  string(REGEX REPLACE "_test\\.cpp$" "" target ${rel})
  string(REPLACE "/" "_" target ${target})
  set(target test_${target})
  add_executable(${target} ${src} $<TARGET_OBJECTS:mix_catch_main>)
  if(module STREQUAL "cli")
    target_link_libraries(${target} PRIVATE Catch2::Catch2 libmix)
    add_dependencies(${target} mixtool)
    target_compile_definitions(${target} PRIVATE MIXTOOL_PATH="$<TARGET_FILE:mixtool>")
  else()
    target_link_libraries(${target} PRIVATE Catch2::Catch2 mix_${module} mix_io)
    # unit tests may include a module's implementation headers (e.g. dem/engine.hpp)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/libmix/src)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    MIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MIX_NIST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/nist")
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 900)
endforeach()

# The report's HTML in headless Chromium (console errors, non-blank screenshot).
add_test(NAME report_html_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/html_check.sh $<TARGET_FILE:mixtool> ${PROJECT_SOURCE_DIR})
set_tests_properties(report_html_chromium PROPERTIES TIMEOUT 600)
# The example lab project's report, built whole into a temporary folder, in headless Chromium.
add_test(NAME report_lab_html_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/html_check.sh $<TARGET_FILE:mixtool> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_SOURCE_DIR}/examples/lab-project)
set_tests_properties(report_lab_html_chromium PROPERTIES TIMEOUT 600)
# The printed report: PDF page sizes, nothing wider than the page, no NaN/inf/e-notation,
# the workbook's sheets (tests/report/print_check.sh).
add_test(NAME report_print_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/print_check.sh $<TARGET_FILE:mixtool> ${PROJECT_SOURCE_DIR})
set_tests_properties(report_print_chromium PROPERTIES TIMEOUT 900)
# The DEM convergence test compacts twelve small specimens: about 1.5 min in a release build,
# about 6.5 min under ASan+UBSan (sharing the machine).
set_tests_properties(test_dem_convergence PROPERTIES TIMEOUT 1800)

# The shipped NIST StRD files are unchanged (tests/data/nist/README.md).
add_test(NAME nist_checksums COMMAND sha256sum --quiet -c SHA256SUMS
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/data/nist)

# `mixtool --version` names the commit built (tests/install/version_check.sh).
add_test(NAME mixtool_version
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/version_check.sh $<TARGET_FILE:mixtool>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
# cmake --install + find_package(mix) + pkg-config, and cpack -G DEB (tests/install/): the
# release artifacts; not under the sanitizers (an ASan libmix.so needs an ASan consumer).
if(NOT MIX_SANITIZE)
  add_test(NAME install_consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_check.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_CXX_COMPILER} ${CMAKE_GENERATOR}
                   "${CMAKE_CXX_COMPILER_LAUNCHER}")
  add_test(NAME install_deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_check.sh ${PROJECT_BINARY_DIR} $<TARGET_FILE:mixtool>)
  # Both run the build's install scripts (which write install_manifest.txt): one at a time.
  set_tests_properties(install_consumer install_deb PROPERTIES RESOURCE_LOCK mix_install TIMEOUT 900)
endif()
# The DEM tests share the machine: OpenMP threads sleep at barriers instead of spinning
# (docs/dem/model.md, Threads).
set_tests_properties(test_dem_gyratory test_dem_gyratory_trials test_dem_convergence test_dem_contact
                     test_dem_lubrication PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# Minutes-long DEM studies at reduced size (docs/dem/validation.md): label `long`.
set_tests_properties(test_dem_binder_response PROPERTIES LABELS long TIMEOUT 1800 ENVIRONMENT OMP_WAIT_POLICY=passive)

# Every `$ mixtool ...` command in README.md runs with its documented exit status and output,
# and every option the README and the docs name exists in that subcommand's --help.
file(GLOB MIX_DOC_PAGES ${PROJECT_SOURCE_DIR}/docs/*.md ${PROJECT_SOURCE_DIR}/docs/dem/*.md)
add_test(NAME readme_commands
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/readme_commands.py $<TARGET_FILE:mixtool>
                 ${PROJECT_SOURCE_DIR} ${MIX_DOC_PAGES})
set_tests_properties(readme_commands PROPERTIES TIMEOUT 1200 ENVIRONMENT OMP_WAIT_POLICY=passive)

# No string literal in libmix names a command-line flag (library messages name fields).
add_test(NAME library_flags COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regress/library_flags.sh ${PROJECT_SOURCE_DIR})
# The numerical modules neither include nor link mix/io and mix/report (their table adapters are in io/).
add_test(NAME layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regress/layers.sh ${PROJECT_SOURCE_DIR})

# Under the sanitizers, LeakSanitizer reports OpenMPI's own allocations (libmpi and the
# plugins it dlopens and unloads, which no suppression can name) when the CLI tests run
# mpirun: leak checking is off for those two tests only; ASan and UBSan still run.
if(MIX_SANITIZE)
  set_property(TEST test_cli_dem test_cli_design APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
