# libFuzzer harnesses (docs/FUZZING.md). Configured only with -DPLUMB_FUZZ=ON and clang:
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja \
#       -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLUMB_FUZZ=ON
# The plumb libraries the harnesses reach are compiled here with coverage instrumentation
# (-fsanitize=fuzzer-no-link) and ASan + UBSan; the harnesses link libFuzzer's main.
# tools/fuzz.sh builds and runs one target.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PLUMB_FUZZ needs clang (libFuzzer): configure with "
                      "CC=clang CXX=clang++ (found ${CMAKE_CXX_COMPILER_ID})")
endif()

set(PLUMB_FUZZ_SANITIZERS address,undefined)
set(PLUMB_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link,${PLUMB_FUZZ_SANITIZERS}
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# Everything the harnesses link, instrumented: coverage then counts plumb's own code
# (Debian's tinygltf and OpenImageIO are prebuilt, uninstrumented; nlohmann's headers are
# compiled into plumb's objects and so are instrumented).
foreach(lib plumb_core plumb_image plumb_materials plumb_env plumb_scene plumb_raster)
  get_target_property(type ${lib} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${lib} PRIVATE ${PLUMB_FUZZ_COMPILE_FLAGS})
    target_link_options(${lib} INTERFACE -fsanitize=${PLUMB_FUZZ_SANITIZERS})
  endif()
endforeach()

# fuzz_<name> from <name>.cpp; every target's entry point is in fuzz_targets.cpp.
function(plumb_fuzzer name)
  add_executable(fuzz_${name} ${name}.cpp fuzz_harness.cpp fuzz_targets.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${PLUMB_FUZZ_COMPILE_FLAGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${PLUMB_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_${name} PRIVATE plumb_scene plumb_env plumb_raster plumb_image TBB::tbb)
  target_compile_definitions(fuzz_${name} PRIVATE
    PLUMB_FUZZ_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  list(APPEND PLUMB_FUZZERS fuzz_${name})
  set(PLUMB_FUZZERS ${PLUMB_FUZZERS} PARENT_SCOPE)
endfunction()

set(PLUMB_FUZZERS)
plumb_fuzzer(scene_file)
plumb_fuzzer(gltf)
plumb_fuzzer(image)
plumb_fuzzer(bindings)
plumb_fuzzer(exr)
add_custom_target(fuzzers DEPENDS ${PLUMB_FUZZERS})
