# Device errors (Embree, GL) end a command with one line, exit 2, no output: under memory
# limits (`plumb render`, `plumb raster`) and through the error paths themselves.
plumb_test(device_test SOURCES device_test.cpp DEPS plumb_raster plumb_accel)
add_dependencies(device_test plumb)
