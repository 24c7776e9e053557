# libFuzzer target for the scene parser (issue 7, item 3), built by build_and_run.sh with clang++
# straight from the sources (not with this project's compiler) and run for a bounded time on the
# seed corpus in corpus/. A ctest test when clang++ is found; without it (or without the libFuzzer
# runtime) the test reports itself skipped (exit 77).
set(VEM_FUZZ_SECONDS 60 CACHE STRING "Seconds the scene-parser fuzzer runs in ctest")
find_program(VEM_CLANGXX NAMES clang++ clang++-14)
if(VEM_CLANGXX)
  add_test(NAME fuzz_scene_parser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_and_run.sh ${VEM_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(fuzz_scene_parser PROPERTIES
                       ENVIRONMENT "FUZZ_CXX=${VEM_CLANGXX}"
                       SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS fuzz)
else()
  add_test(NAME fuzz_scene_parser
           COMMAND ${CMAKE_COMMAND} -E echo "fuzz: SKIPPED: clang++ not found (apt-get install clang libclang-rt-14-dev)")
  set_tests_properties(fuzz_scene_parser PROPERTIES
                       PASS_REGULAR_EXPRESSION "SKIPPED" LABELS fuzz)
endif()
