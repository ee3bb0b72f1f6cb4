# One GoogleTest executable per area, so that areas build and fail independently.
# ../shared/assets is where the real models live; tests that need it skip when absent.
get_filename_component(PLUMB_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)
set(PLUMB_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-output")
file(MAKE_DIRECTORY ${PLUMB_TEST_OUTPUT_DIR})

# ---- Labels ---------------------------------------------------------------------------------
# Every test (one ctest test per GoogleTest test) carries the labels that apply of:
#   gl      needs an OpenGL context (EGL; llvmpipe will do): the GL side in process, or a
#           plumb command that renders with GL (raster, check, diagnose, furnace). With no
#           context these fail or skip; `ctest -LE gl` runs everything else.
#   assets  reads ../shared/assets (skips, saying so, where it is absent).
#   slow    takes more than about 3 s by itself (GoogleTest's own time, on a busy two-core
#           machine; the longest take minutes). Process start-up is not counted: about 0.5 s
#           of CPU for every test executable that links OpenImageIO.
#   cli     runs the plumb binary end to end (exit codes, messages, files left behind).
# and the areas' own: bad-input, fuzz. A test with none of assets, slow and cli is a unit
# test (gl or not): `ctest --preset fast` runs those (see "Unit batches" below).
#
# plumb_test(<name> SOURCES <file>... [DEPS <target>...] [LABELS <label>...] [LABEL <label>])
#   One executable; each of its tests carries LABELS (LABEL: one label, the older spelling)
#   unless plumb_test_labels says otherwise for it. A new test gets its executable's LABELS:
#   give an executable the labels most of its tests need and name the exceptions.
# plumb_test_labels(<name> TESTS <pattern>... LABELS [<label>...])
#   The tests of <name> whose full name (Suite.Test, or Prefix/Suite.Test/Param) matches one
#   of the gtest-style patterns (* any characters, ? one) carry exactly LABELS instead (none
#   when LABELS is empty). For a test that several calls match, the last one wins.
#
# gtest_discover_tests applies its PROPERTIES to every test of an executable and flattens a
# list value (LABELS "gl;slow" becomes two arguments), so the labels are set by a script of
# our own, run by ctest after the discovered tests' script (TEST_INCLUDE_FILES), test by
# test from the executable's list of tests (<name>_TESTS).
#
# Unit batches: each test is its own process, and starting one that links OpenImageIO costs
# about half a second of CPU (the dynamic loader, ~260 libraries), more than most unit tests
# take. With ctest's configuration "fast" (-C fast, what the fast preset passes), the script
# also registers <name>.unit, one process running all of <name>'s unit tests without gl
# (label unit), and <name>.unit-gl for those with gl (labels unit, gl). They exist only in
# that configuration, so that no other run holds a test twice.

function(plumb_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} test_main.cpp)
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest)
  target_compile_definitions(${name} PRIVATE
    PLUMB_SHARED_DIR="${PLUMB_SHARED_DIR}"
    PLUMB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PLUMB_TEST_OUTPUT_DIR="${PLUMB_TEST_OUTPUT_DIR}"
    PLUMB_EXE="$<TARGET_FILE:plumb>"
    PLUMB_TOOLS_DIR="${CMAKE_BINARY_DIR}/tools")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  set_property(TARGET ${name} PROPERTY PLUMB_TEST_LABELS ${T_LABELS} ${T_LABEL})
  set_property(TARGET ${name} PROPERTY PLUMB_TEST_RULES 0)
  set_property(GLOBAL APPEND PROPERTY PLUMB_TEST_TARGETS ${name})
endfunction()

function(plumb_test_labels name)
  cmake_parse_arguments(T "" "" "TESTS;LABELS" ${ARGN})
  if(NOT T_TESTS)
    message(FATAL_ERROR "plumb_test_labels(${name}): TESTS names no pattern")
  endif()
  set(alternatives)
  foreach(pattern IN LISTS T_TESTS)
    # gtest pattern -> CMake regular expression: escape the specials, then * and ?.
    string(REGEX REPLACE "([][.^$+(){}|\\\\])" "\\\\\\1" re "${pattern}")
    string(REPLACE "*" ".*" re "${re}")
    string(REPLACE "?" "." re "${re}")
    list(APPEND alternatives "${re}")
    set_property(GLOBAL APPEND PROPERTY PLUMB_TEST_PATTERNS_${name} "${pattern}")
    set_property(GLOBAL APPEND PROPERTY PLUMB_TEST_PATTERN_REGEXES_${name} "^${re}$")
  endforeach()
  list(JOIN alternatives "|" re)
  get_property(n TARGET ${name} PROPERTY PLUMB_TEST_RULES)
  math(EXPR n "${n} + 1")
  set_property(TARGET ${name} PROPERTY PLUMB_TEST_RULES ${n})
  set_property(TARGET ${name} PROPERTY PLUMB_TEST_RULE_${n}_REGEX "^(${re})$")
  set_property(TARGET ${name} PROPERTY PLUMB_TEST_RULE_${n}_LABELS "${T_LABELS}")
endfunction()

# The labels script of one executable (see above), written at generate time.
function(plumb_write_test_labels name)
  get_property(labels TARGET ${name} PROPERTY PLUMB_TEST_LABELS)
  get_property(n TARGET ${name} PROPERTY PLUMB_TEST_RULES)
  set(rules "")
  if(n GREATER 0)
    foreach(i RANGE 1 ${n})
      get_property(re TARGET ${name} PROPERTY PLUMB_TEST_RULE_${i}_REGEX)
      get_property(l TARGET ${name} PROPERTY PLUMB_TEST_RULE_${i}_LABELS)
      string(APPEND rules "  if(_t MATCHES [==[${re}]==])\n    set(_l \"${l}\")\n  endif()\n")
    endforeach()
  endif()
  # A pattern that matches no test (a test renamed or gone) would silently leave labels
  # off: the script says so, on every ctest run, until the pattern is fixed.
  get_property(patterns GLOBAL PROPERTY PLUMB_TEST_PATTERNS_${name})
  get_property(regexes GLOBAL PROPERTY PLUMB_TEST_PATTERN_REGEXES_${name})
  set(checks "")
  list(LENGTH patterns np)
  if(np GREATER 0)
    math(EXPR last "${np} - 1")
    foreach(k RANGE 0 ${last})
      list(GET patterns ${k} pattern)
      list(GET regexes ${k} re)
      string(APPEND checks "  set(_hit FALSE)
  foreach(_t IN LISTS ${name}_TESTS)
    if(_t MATCHES [==[${re}]==])
      set(_hit TRUE)
      break()
    endif()
  endforeach()
  if(NOT _hit)
    message(WARNING [==[tests/*.cmake: plumb_test_labels(${name} TESTS ${pattern} ...) matches no test of ${name}]==])
  endif()
")
    endforeach()
  endif()
  set(dir "${CMAKE_CURRENT_BINARY_DIR}")
  set(script "${dir}/${name}_labels.cmake")
  file(GENERATE OUTPUT "${script}" CONTENT
"# Generated by tests/CMakeLists.txt (plumb_test, plumb_test_labels): the labels of
# ${name}'s tests, and in configuration \"fast\" its unit batches.
set(_unit)
set(_unit_gl)
foreach(_t IN LISTS ${name}_TESTS)
  set(_l \"${labels}\")
${rules}  if(_l)
    set_tests_properties(\"\${_t}\" PROPERTIES LABELS \"\${_l}\")
  endif()
  # The slow tests first: ctest starts the costliest first, and without a recorded history
  # (a fresh clone's CI) or with one it cannot read back (a parametrised test's name holds
  # spaces) every test costs the same, so a slow one left to the end is a tail.
  if(\"\${_l}\" MATCHES \"(^|;)slow(;|$)\")
    set_tests_properties(\"\${_t}\" PROPERTIES COST 100)
  endif()
  if(NOT \"\${_l}\" MATCHES \"(^|;)(assets|slow|cli)(;|$)\")
    if(\"\${_l}\" MATCHES \"(^|;)gl(;|$)\")
      list(APPEND _unit_gl \"\${_t}\")
    else()
      list(APPEND _unit \"\${_t}\")
    endif()
  endif()
endforeach()
if(DEFINED ${name}_TESTS)
${checks}endif()
if(CTEST_CONFIGURATION_TYPE MATCHES \"^[Ff][Aa][Ss][Tt]$\")
  if(NOT DEFINED ${name}_TESTS)
    add_test(${name}.unit ${name}_NOT_BUILT)
    set_tests_properties(${name}.unit PROPERTIES LABELS unit)
  endif()
  foreach(_batch unit unit_gl)
    if(_\${_batch})
      string(REPLACE \"_\" \"-\" _suffix \"\${_batch}\")
      string(REPLACE \";\" \":\" _filter \"\${_\${_batch}}\")
      add_test(${name}.\${_suffix} [==[$<TARGET_FILE:${name}>]==] \"--gtest_filter=\${_filter}\")
      set(_bl unit)
      if(_batch STREQUAL \"unit_gl\")
        set(_bl \"unit;gl\")
      endif()
      set_tests_properties(${name}.\${_suffix} PROPERTIES LABELS \"\${_bl}\"
                           WORKING_DIRECTORY [==[${dir}]==] TIMEOUT 300)
    endif()
  endforeach()
endif()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()

file(GLOB area_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${area_lists})
  include(${f})
endforeach()

# After every area's gtest_discover_tests, so that ctest runs the labels scripts after the
# scripts that add the discovered tests.
get_property(plumb_test_targets GLOBAL PROPERTY PLUMB_TEST_TARGETS)
foreach(t IN LISTS plumb_test_targets)
  plumb_write_test_labels(${t})
endforeach()

# Formatting (docs/CODE_STYLE.md): every C++ source as clang-format writes it at 100 columns.
add_test(NAME Format.SourcesAreClangFormatted
         COMMAND ${CMAKE_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(Format.SourcesAreClangFormatted PROPERTIES LABELS "unit;format" TIMEOUT 300)
