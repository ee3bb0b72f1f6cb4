# plumb compare: metrics, SSIM, regions, z-test, colour maps, report, CLI.
plumb_test(compare_test SOURCES compare_test.cpp DEPS plumb_compare plumb_image nlohmann_json::nlohmann_json)
plumb_test_labels(compare_test TESTS CompareCli.* CompareVerdict.* LABELS cli)
plumb_test_labels(compare_test TESTS CompareCli.BadInputExitsTwoWithOneLine
                  CompareCli.FlipFiguresAndThresholds
                  CompareCli.BackFacesLeftOutForProgramsWithoutFrontFacing
                  CompareVerdict.ErrorOnOneSmallObjectFails LABELS cli slow)
# Renders both sides (plumb render and raster) before comparing.
plumb_test_labels(compare_test TESTS CompareCli.BothRenderersMarkBackFacesOfADoubleSidedPlane
                  LABELS cli gl slow)
# Headless Chromium (skipped without it).
plumb_test_labels(compare_test TESTS CompareReport.OpensInHeadlessChromium LABELS slow)
add_dependencies(compare_test plumb)
# FLIP against tests/data/flip_reference.py (python3) and the papers' formulas.
plumb_test(flip_test SOURCES flip_test.cpp DEPS plumb_compare plumb_image)
plumb_test_labels(flip_test TESTS Flip.LdrMatchesIndependentPythonImplementation LABELS slow)
