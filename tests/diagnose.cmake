# `plumb diagnose`: the catalogue's switches against their references, the diagnosis of
# the reference programs (no finding) and of every mutation of the catalogue (the planted
# mistake first: the confusion list of docs/DIAGNOSIS.md), on llvmpipe at 64 pixels wide.
plumb_test(diagnose_test SOURCES diagnose_test.cpp DEPS plumb_diagnose LABELS gl slow)
# The catalogue, the C++ switches and the hypothesis cache: unit tests, no GL.
plumb_test_labels(diagnose_test TESTS Catalogue.* MistakenBrdf.* HypothesisShading.*
                  HypothesisCache.* ProgramReading.ShadeInputsRoundTrip LABELS)
plumb_test_labels(diagnose_test TESTS ProgramReading.CourseProgramsReadTheirLevel LABELS gl)
plumb_test_labels(diagnose_test TESTS DiagnoseCli.* CheckCli.* DiagnoseVerdict.*
                  LABELS cli gl slow)
add_dependencies(diagnose_test plumb)
