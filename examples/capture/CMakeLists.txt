# TP8 as a course application, once clean and once per planted application-side mistake
# (tp8.cpp lists them): tp8, tp8-sampler-units-collide, ...
set(tp8_plants NONE SAMPLER_UNITS_COLLIDE TEXTURE_ROLE_MISMATCH UNIFORM_NEVER_SET
    MATRIX_NOT_INVERTIBLE NORMAL_MATRIX_INCONSISTENT TEXTURE_COLOUR_SPACE TEXTURE_INCOMPLETE
    CUBEMAP_FACES_MISPLACED GL_ERROR NOTHING_DRAWN FRAMEBUFFER_SRGB
    CUBEMAP_FACE_SIZES COLOUR_MASK)
foreach(plant ${tp8_plants})
  if(plant STREQUAL "NONE")
    set(target tp8)
  else()
    string(TOLOWER "${plant}" lower)
    string(REPLACE "_" "-" lower "${lower}")
    set(target tp8-${lower})
  endif()
  add_executable(${target} tp8.cpp)
  target_compile_definitions(${target} PRIVATE PLANT=PLANT_${plant}
                             TP8_SHADER_DIR="${CMAKE_SOURCE_DIR}/examples/course")
  target_link_libraries(${target} PRIVATE PkgConfig::GLFW PkgConfig::EPOXY glm::glm)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
endforeach()
