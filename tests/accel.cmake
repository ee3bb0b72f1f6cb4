# Embree scenes (src/accel) and raster-equivalent's course-level models. Unit tests.
plumb_test(accel_test SOURCES accel_test.cpp DEPS plumb_integrators)
