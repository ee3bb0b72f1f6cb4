# Device errors (Embree, GL) end a command with one line, exit 2, no output: under memory
# limits (`plumb render`, `plumb raster`) and through the error paths themselves.
plumb_test(device_test SOURCES device_test.cpp DEPS plumb_raster plumb_accel)
# The limited runs each start the binary several times.
plumb_test_labels(device_test TESTS DeviceErrors.EmbreeOutOfMemoryEndsRender LABELS cli slow)
plumb_test_labels(device_test TESTS DeviceErrors.GlErrorsThrowWithTheDriversWords LABELS gl)
plumb_test_labels(device_test TESTS DeviceErrors.GlOutOfMemoryEndsRaster LABELS cli gl slow)
add_dependencies(device_test plumb)
