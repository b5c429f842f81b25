# Fuzz targets (LLVMFuzzerTestOneInput), one file each: fuzz_<name>.cpp.
# - With MIX_BUILD_FUZZ (the `fuzz` preset, clang): libFuzzer executables fuzz_<name>,
#   run by `./build.sh fuzz [SECONDS]` (fuzz/run.sh); the `fuzz_all` target builds them.
# - Otherwise (the normal test suite): fuzz_<name>_replay, the same target with the
#   standalone driver replay_main.cpp, run by ctest (label `fuzz`) on the seed corpus
#   and a fixed number of deterministic mutations of it.
# Seeds: fuzz/corpus/<name>/ (committed, small) and, for the CSV-based targets, every
# datasets/*.csv with the option byte '@' put in front (fuzz_input.hpp), for `project`
# the shipped project files, written at configure time into <build>/fuzz/seeds/<name>/.

set(MIX_FUZZ_TARGETS csv gradation summary_stats mastercurve_json project)
set(MIX_FUZZ_CSV_TARGETS csv gradation)   # seeded from datasets/*.csv
set(MIX_FUZZ_REPLAY_RUNS 2000 CACHE STRING "Mutations each fuzz replay test runs")

set(fuzz_libs_csv mix_io)
set(fuzz_libs_gradation mix_gradation mix_io)
set(fuzz_libs_summary_stats mix_stats)
set(fuzz_libs_mastercurve_json mix_mastercurve)
set(fuzz_libs_project mix_report)
# The project target is seeded with the shipped project files too.
set(fuzz_seed_files_project ${PROJECT_SOURCE_DIR}/datasets/mixtool.toml
                            ${PROJECT_SOURCE_DIR}/examples/lab-project/mixtool.toml)

file(GLOB dataset_csvs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/datasets/*.csv)
set(seed_root ${CMAKE_CURRENT_BINARY_DIR}/seeds)
foreach(name IN LISTS MIX_FUZZ_TARGETS)
  file(REMOVE_RECURSE ${seed_root}/${name})
  file(GLOB committed CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*)
  file(MAKE_DIRECTORY ${seed_root}/${name})
  if(committed)
    file(COPY ${committed} DESTINATION ${seed_root}/${name})
  endif()
  foreach(f IN LISTS fuzz_seed_files_${name})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
    string(REPLACE "/" "_" flat ${rel})
    configure_file(${f} ${seed_root}/${name}/${flat} COPYONLY)
  endforeach()
  if(name IN_LIST MIX_FUZZ_CSV_TARGETS)
    foreach(csv IN LISTS dataset_csvs)
      get_filename_component(base ${csv} NAME)
      file(READ ${csv} content)
      file(WRITE ${seed_root}/${name}/datasets_${base} "@${content}")
    endforeach()
  endif()
endforeach()

add_custom_target(fuzz_all)
foreach(name IN LISTS MIX_FUZZ_TARGETS)
  if(MIX_BUILD_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} fuzz_${name}.cpp ${fuzz_extra_${name}})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all ${exe})
  else()
    set(exe fuzz_${name}_replay)
    add_executable(${exe} fuzz_${name}.cpp ${fuzz_extra_${name}} replay_main.cpp)
    add_test(NAME fuzz_${name} COMMAND ${exe} -runs=${MIX_FUZZ_REPLAY_RUNS} ${seed_root}/${name})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  target_link_libraries(${exe} PRIVATE ${fuzz_libs_${name}})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools)
endforeach()
