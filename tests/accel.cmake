plumb_test(accel_test SOURCES accel_test.cpp DEPS plumb_integrators)
