# The GL side (src/raster, materials/glsl) against the C++ side in one process, on llvmpipe
# with no display (surfaceless EGL): the reference programs against raster-equivalent, aov
# and the C++ twins, the layers pixel by pixel, GLSL error mapping, and `plumb raster`.
plumb_test(raster_test SOURCES raster_test.cpp DEPS plumb_raster plumb_integrators)
add_dependencies(raster_test plumb)
