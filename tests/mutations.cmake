# The catalogue's mistakes planted in the reference GLSL (src/diagnose/mutations.cpp): every
# entry has a mutation that plants, compiles, links and changes the image of its scene
# (scenes/diagnose/), the precompute ones fail their own table; and the course-style program
# of examples/course/pbr_ibl.* matches the reference (in process and through `plumb check`).
# On llvmpipe, about 30 s.
plumb_test(mutations_test SOURCES mutations_test.cpp DEPS plumb_diagnose plumb_raster
           LABELS gl slow)
# The catalogue's coverage and the planting's failure: text only, no GL.
plumb_test_labels(mutations_test TESTS Mutations.EveryCatalogueEntryHasOne
                  Mutations.ChangedReferenceThrowsNamingTheFile LABELS)
plumb_test_labels(mutations_test TESTS CourseProgram.PlumbCheckPasses LABELS cli gl slow)
add_dependencies(mutations_test plumb)
