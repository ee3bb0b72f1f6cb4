# The integrators' physics (integrators/): white furnaces against closed forms and the
# independent albedo quadrature (tests/data/albedo_*.csv), punctual lights against their
# closed forms, convergence, determinism, NaN handling, the split-sum formula on the
# independent LUT quadrature (tests/data/brdf_lut_*.csv), mirrors and the AOV layers.
plumb_test(integrators_test SOURCES furnace_test.cpp integrator_test.cpp DEPS plumb_integrators)
plumb_test_labels(integrators_test TESTS Furnace.* Integrators.LocalVsRasterEquivalentConstantEnv
                  Integrators.RasterEquivalentMatchesSplitSumFormula
                  Integrators.MirrorSphereReflectsEnvironment LABELS slow)
