# The course applications, once clean and once per planted application-side mistake (the
# sources list them): TP8 (tp8, tp8-sampler-units-collide, ...) and TP9 (tp9, ...).
function(course_app name shader_dir)
  foreach(plant ${ARGN})
    if(plant STREQUAL "NONE")
      set(target ${name})
    else()
      string(TOLOWER "${plant}" lower)
      string(REPLACE "_" "-" lower "${lower}")
      set(target ${name}-${lower})
    endif()
    string(TOUPPER "${name}" upper)
    add_executable(${target} ${name}.cpp)
    target_compile_definitions(${target} PRIVATE PLANT=PLANT_${plant}
                               ${upper}_SHADER_DIR="${shader_dir}")
    target_link_libraries(${target} PRIVATE PkgConfig::GLFW PkgConfig::EPOXY glm::glm)
    if(PLUMB_SANITIZE)
      # The applications stand for the user's own program, which runs under apitrace's
      # LD_PRELOAD wrapper, where an ASan runtime would have to come first: built plain.
      target_compile_options(${target} PRIVATE -fno-sanitize=all)
      target_link_options(${target} PRIVATE -fno-sanitize=all)
    endif()
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                          ${CMAKE_BINARY_DIR}/examples)
  endforeach()
endfunction()
course_app(tp8 "${CMAKE_SOURCE_DIR}/examples/course" NONE SAMPLER_UNITS_COLLIDE
           TEXTURE_ROLE_MISMATCH UNIFORM_NEVER_SET MATRIX_NOT_INVERTIBLE
           NORMAL_MATRIX_INCONSISTENT TEXTURE_COLOUR_SPACE TEXTURE_INCOMPLETE
           CUBEMAP_FACES_MISPLACED GL_ERROR NOTHING_DRAWN FRAMEBUFFER_SRGB CUBEMAP_FACE_SIZES
           COLOUR_MASK CUBEMAP_FACES_FLIPPED HIDDEN_DRAW)
course_app(tp9 "${CMAKE_SOURCE_DIR}/examples/course" NONE UNIFORM_NEVER_SET LIGHTS_COUNT_ONE)
