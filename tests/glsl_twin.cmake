# Term-level twin tests (issue 12, section 5): each GLSL function of materials/ (ggx, fresnel,
# lambert, brdf, normal_map, blinn_phong, punctual_light, glsl/lights) evaluated on a grid of
# inputs in a fragment shader on llvmpipe (surfaceless EGL), against its C++ twin at the same
# float inputs, to the precision GLSL guarantees.
plumb_test(glsl_twin_test SOURCES glsl_twin_test.cpp DEPS plumb_raster LABEL gl)
