# Materials: the BRDF terms and their composition, sampling (chi-square, tests/chi2.h), and
# Monte Carlo albedos against the known-answer tables of tools/albedo_quadrature and
# tools/brdf_lut_quadrature (tests/data/albedo_*.csv, brdf_lut_*.csv).
plumb_test(materials_test SOURCES ggx_test.cpp sampling_test.cpp brdf_test.cpp DEPS plumb_materials)
plumb_test_labels(materials_test TESTS GgxSampling.ChiSquare BrdfSampling.ChiSquare LABELS slow)
