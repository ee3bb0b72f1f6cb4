# Image-based lighting: the split-sum tables (src/env/ibl_tables.cpp) and the environment's
# importance sampling for the path tracer (src/env/env_sampling.cpp).
plumb_test(ibl_test SOURCES ibl_tables_test.cpp env_sampling_test.cpp DEPS plumb_env)
plumb_test_labels(ibl_test TESTS IblTables.WhiteEnvironmentGivesOne
                  IblTables.LinearEnvironmentMatchesClosedForm IblTables.PrefilterMatchesBruteForce
                  IblTables.LutMatchesQuadrature IblTables.CacheHitsAndRecoversFromCorruption
                  EnvSampling.PdfIntegratesToOne LABELS slow)
