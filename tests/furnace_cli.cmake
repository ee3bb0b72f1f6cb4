# plumb furnace (src/furnace, src/cli/furnace.cpp, src/diagnose/precompute_findings.cpp): the
# furnace's independent quadrature against the tools' tables (tests/data), and the command
# end to end on the reference programs and on mutated ones (src/diagnose/mutations.h).
plumb_test(furnace_cli_test SOURCES furnace_cli_test.cpp
           DEPS plumb_furnace plumb_diagnose nlohmann_json::nlohmann_json)
plumb_test_labels(furnace_cli_test TESTS FurnaceQuadrature.DfgMatchesToolTables
                  PrecomputeFindings.UnweightedPrefilterMatchesClosedForm LABELS slow)
plumb_test_labels(furnace_cli_test TESTS FurnaceCli.* LABELS cli gl slow)
add_dependencies(furnace_cli_test plumb)
