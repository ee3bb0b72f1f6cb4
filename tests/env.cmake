# Environment maps (cube maps, equirect conversion, loading) and images (colour, EXR,
# OpenColorIO previews).
plumb_test(env_test SOURCES cubemap_test.cpp equirect_test.cpp image_test.cpp
           radiance_check_test.cpp DEPS plumb_env)
plumb_test_labels(env_test TESTS Env.YokohamaLoadsDecoded Env.VeniceLoads LABELS assets)
