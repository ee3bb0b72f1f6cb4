# Independent programs: quadrature tables that share no code with the renderer, and
# benchmarks. Each tools/*.cpp is one program.
file(GLOB tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${tool_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.deps)
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.deps deps)
    target_link_libraries(${name} PRIVATE ${deps})
  endif()
endforeach()
