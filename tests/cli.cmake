# End-to-end tests of the plumb command line: exit codes, one-line errors, no half files.
plumb_test(cli_test SOURCES cli_test.cpp DEPS plumb_image nlohmann_json::nlohmann_json
           LABELS cli)
plumb_test_labels(cli_test TESTS Cli.HelpAndUsage Cli.BadInputGivesOneLineAndExitTwo
                  Cli.RenderIsDeterministicAcrossThreadCounts LABELS cli slow)
plumb_test_labels(cli_test TESTS Cli.InfoOnBoxTexturedMatchesItsJson Cli.TruncatedGlb
                  LABELS cli assets)
# plumb check and raster.
plumb_test_labels(cli_test TESTS Cli.CheckPassesTheReferenceAndFailsAPlantedBug
                  Cli.InterruptLeavesNothingBehind
                  Cli.StaleStagingFolderIsRemovedByTheNextRun
                  Cli.ReportIntoAnExistingFolderKeepsItsOtherFiles
                  Cli.CheckFailsNanAndEmptyPrograms Cli.CheckJudgesTheSkyboxOnEveryPixel
                  LABELS cli gl slow)
add_dependencies(cli_test plumb)
