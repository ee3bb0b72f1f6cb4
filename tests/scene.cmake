plumb_test(scene_test SOURCES camera_test.cpp procedural_test.cpp scene_file_test.cpp
           frame_inputs_test.cpp DEPS plumb_scene)
