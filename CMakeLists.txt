cmake_minimum_required(VERSION 3.20)
project(plumb VERSION 0.1 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLUMB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra)
if(PLUMB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- Dependencies: Debian 12 packages (tools/setup.sh installs them) --------------------
find_package(PkgConfig REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(Imath REQUIRED)
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
# OpenImageIO's CMake config names /usr/include/opencv4, which is absent on Debian unless
# libopencv-dev is installed; OpenColorIO's config sits where find_package does not look.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
pkg_check_modules(TINYGLTF REQUIRED IMPORTED_TARGET tinygltf)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

# Where plumb finds its bundled data (OCIO config, GLSL programs) when run from the build
# tree; PLUMB_DATA_DIR in the environment overrides it.
add_compile_definitions(PLUMB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# ---- One static library per folder of src/ (the folder tells the architecture) ---------
function(plumb_module name)
  cmake_parse_arguments(M "" "" "DIRS;DEPS" ${ARGN})
  set(srcs)
  foreach(d ${M_DIRS})
    file(GLOB s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${d}/*.cpp)
    list(APPEND srcs ${s})
  endforeach()
  if(srcs)
    add_library(plumb_${name} STATIC ${srcs})
    set(vis PUBLIC)
  else()
    add_library(plumb_${name} INTERFACE)
    set(vis INTERFACE)
  endif()
  target_link_libraries(plumb_${name} ${vis} ${M_DEPS})
  target_include_directories(plumb_${name} ${vis} ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
endfunction()

plumb_module(core DIRS src/core DEPS glm::glm Threads::Threads)
plumb_module(image DIRS src/image DEPS plumb_core PkgConfig::OIIO PkgConfig::OCIO
             OpenEXR::OpenEXR Imath::Imath)
plumb_module(env DIRS src/env DEPS plumb_image plumb_materials TBB::tbb)
plumb_module(scene DIRS src/scene DEPS plumb_env plumb_materials PkgConfig::TINYGLTF nlohmann_json::nlohmann_json)
plumb_module(materials DIRS materials DEPS plumb_core)
plumb_module(accel DIRS src/accel DEPS plumb_scene embree)
plumb_module(integrators DIRS integrators DEPS plumb_accel plumb_materials plumb_env TBB::tbb)
plumb_module(raster DIRS src/raster DEPS plumb_scene plumb_materials PkgConfig::EGL PkgConfig::EPOXY)
plumb_module(compare DIRS src/compare DEPS plumb_image nlohmann_json::nlohmann_json)
plumb_module(diagnose DIRS src/diagnose DEPS plumb_integrators plumb_raster plumb_compare)
plumb_module(furnace DIRS src/furnace DEPS plumb_diagnose plumb_integrators plumb_raster plumb_compare nlohmann_json::nlohmann_json)
plumb_module(capture DIRS src/capture DEPS plumb_diagnose plumb_raster nlohmann_json::nlohmann_json)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(plumb ${cli_srcs})
target_link_libraries(plumb PRIVATE plumb_capture plumb_furnace plumb_diagnose plumb_integrators plumb_raster plumb_compare
                      CLI11::CLI11)

# ---- Tests and tools ---------------------------------------------------------------------
enable_testing()
include(GoogleTest)
# The course-style application `plumb capture` is tested on (examples/capture), when GLFW is
# installed (tools/setup.sh installs it).
pkg_check_modules(GLFW IMPORTED_TARGET glfw3)
if(GLFW_FOUND)
  add_subdirectory(examples/capture)
endif()
add_subdirectory(tests)
add_subdirectory(tools)
if(PLUMB_FUZZ)  # libFuzzer harnesses, clang only (docs/FUZZING.md)
  add_subdirectory(fuzz)
endif()
