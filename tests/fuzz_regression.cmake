# Replays every input under data/fuzz/<target>/ (the minimised crashes the fuzzers found,
# docs/FUZZING.md) through the entry points the harnesses use (fuzz/fuzz_targets.h), in
# the normal build: no crash, and either success or an InputError with a message.
# ctest -L fuzz.
plumb_test(fuzz_regression_test
           SOURCES fuzz_regression_test.cpp ${CMAKE_SOURCE_DIR}/fuzz/fuzz_targets.cpp
           LABELS fuzz DEPS plumb_scene plumb_env plumb_raster plumb_image)
target_include_directories(fuzz_regression_test PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
target_compile_definitions(fuzz_regression_test PRIVATE
  PLUMB_FUZZ_FIXTURES_DIR="${CMAKE_SOURCE_DIR}/fuzz/fixtures"
  PLUMB_FUZZ_CORPUS_DIR="${CMAKE_SOURCE_DIR}/fuzz/corpus")
