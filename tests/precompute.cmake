# The GPU precomputation of the split-sum tables (src/raster/gpu_precompute.cpp, the
# precompute shaders of materials/glsl/) against the CPU tables (src/env/ibl_tables.cpp),
# table against table (src/raster/precompute_check.cpp), on llvmpipe.
plumb_test(precompute_test SOURCES precompute_test.cpp DEPS plumb_raster plumb_integrators
           LABELS gl)
plumb_test_labels(precompute_test TESTS GpuPrecompute.ReferenceMatchesCpuTables*
                  GpuPrecompute.MutatedUserShadersFailTheirTable LABELS gl slow)
