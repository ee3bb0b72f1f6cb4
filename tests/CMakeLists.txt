# One GoogleTest executable per area, so that areas build and fail independently.
# ../shared/assets is where the real models live; tests that need it skip when absent.
get_filename_component(PLUMB_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)
set(PLUMB_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-output")
file(MAKE_DIRECTORY ${PLUMB_TEST_OUTPUT_DIR})

function(plumb_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES} test_main.cpp)
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest)
  target_compile_definitions(${name} PRIVATE
    PLUMB_SHARED_DIR="${PLUMB_SHARED_DIR}"
    PLUMB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PLUMB_TEST_OUTPUT_DIR="${PLUMB_TEST_OUTPUT_DIR}"
    PLUMB_EXE="$<TARGET_FILE:plumb>"
    PLUMB_TOOLS_DIR="${CMAKE_BINARY_DIR}/tools")
  set(props)
  if(T_LABEL)
    set(props PROPERTIES LABELS ${T_LABEL})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${props})
endfunction()

file(GLOB area_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${area_lists})
  include(${f})
endforeach()
