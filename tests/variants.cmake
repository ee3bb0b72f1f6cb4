# The diagnosis on the independently written corpus of tests/data/variants/ (issue 13): every
# buggy program diagnosed as its family first, every clean one matched. One test per group of
# programs (Variants/Corpus.EachProgramDiagnosedAsItsFamily/<group>), run in parallel; each
# takes 20 to 60 s on llvmpipe.
plumb_test(variants_test SOURCES variants_test.cpp DEPS nlohmann_json::nlohmann_json
           LABELS gl slow cli)
add_dependencies(variants_test plumb)
