# Hold-out tests of the calibrated compare defaults (docs/CALIBRATION.md): plumb check on the
# course's programs, the course report's shaders (tests/data/seed/) and scenes on the real
# models of ../shared/assets (skipped without it), none of which tools/calibrate.py saw.
# Labels gl (needs the EGL/GL harness), slow (about a minute on llvmpipe), cli (plumb check)
# and, for the models, assets. Registered with add_test, one per group, with plumb_test's
# definitions.
add_executable(heldout_test heldout_test.cpp test_main.cpp)
target_link_libraries(heldout_test PRIVATE GTest::gtest nlohmann_json::nlohmann_json)
target_compile_definitions(heldout_test PRIVATE
  PLUMB_SHARED_DIR="${PLUMB_SHARED_DIR}"
  PLUMB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PLUMB_TEST_OUTPUT_DIR="${PLUMB_TEST_OUTPUT_DIR}"
  PLUMB_EXE="$<TARGET_FILE:plumb>")
add_dependencies(heldout_test plumb)
foreach(group "CheckPlant.*" "HeldOut.Course*" "HeldOut.Seed*" "Models/HeldOutAssets.*")
  string(REGEX REPLACE "[^A-Za-z]" "" name "${group}")
  add_test(NAME heldout.${name} COMMAND heldout_test --gtest_filter=${group})
  set(labels gl slow cli)
  if(group MATCHES "Assets")
    list(APPEND labels assets)
  endif()
  set_tests_properties(heldout.${name} PROPERTIES LABELS "${labels}"
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)
endforeach()
