# tests/fuzz: the readers under fuzz (fuzz_readers.h), their libFuzzer targets (SCR_BUILD_FUZZ, clang;
# scripts/fuzz.sh builds and runs them), the seed corpora (corpus/<reader>/), the inputs that fuzzing found
# (crashes/<reader>/) and the corpus test that feeds all of them to the same readers in every ctest.
add_library(scr_fuzz_readers STATIC fuzz_readers.cpp)
target_include_directories(scr_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(scr_fuzz_readers PUBLIC scr::data scr::net_config scr::train_config PRIVATE scr_warnings)

if(SCR_BUILD_FUZZ)
  set(SCR_FUZZ_TARGETS "")
  foreach(reader pose split scene_config model_json train_state image intrinsics coord_cache metrics)
    add_executable(fuzz_${reader} fuzz_target.cpp)
    target_compile_definitions(fuzz_${reader} PRIVATE SCR_FUZZ_READER=read_${reader})
    target_link_libraries(fuzz_${reader} PRIVATE scr_fuzz_readers scr_warnings)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${reader} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    list(APPEND SCR_FUZZ_TARGETS fuzz_${reader})
  endforeach()
  # The JSON readers get a structure-aware mutator beside libFuzzer's own (json_mutator.cpp).
  foreach(reader scene_config model_json train_state)
    target_sources(fuzz_${reader} PRIVATE json_mutator.cpp)
  endforeach()
  add_custom_target(fuzz_targets DEPENDS ${SCR_FUZZ_TARGETS})
endif()

if(SCR_BUILD_TESTS)
  scr_add_test(test_fuzz_corpus SOURCES corpus_test.cpp DEPS scr_fuzz_readers scr_test_common)
  target_compile_definitions(test_fuzz_corpus PRIVATE SCR_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
