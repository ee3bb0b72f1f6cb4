# The GL side (src/raster, materials/glsl) against the C++ side in one process, on llvmpipe
# with no display (surfaceless EGL): the reference programs against raster-equivalent, aov
# and the C++ twins, the layers pixel by pixel, GLSL error mapping, and `plumb raster`.
plumb_test(raster_test SOURCES raster_test.cpp DEPS plumb_raster plumb_integrators LABELS gl)
plumb_test_labels(raster_test TESTS RasterVsReference.PbrIblSphereGrid*
                  RasterVsReference.PbrDirectSphereGrid*
                  RasterVsReference.PrefilterLodFollowsTheTablesLevelCount LABELS gl slow)
plumb_test_labels(raster_test TESTS UserProgram.OutputEncodingsInvert LABELS)
plumb_test_labels(raster_test TESTS RasterCli.* LABELS cli gl slow)
add_dependencies(raster_test plumb)
