# blender: the tfwarp_blender add-on (installed by packaging/install.cmake) and its headless test,
# run when Blender is installed and the Python module is built (Debian's Blender 3.4 runs the
# system Python 3.11, so it imports the same module).
find_program(BLENDER_EXECUTABLE blender)
if(TFWARP_TESTS AND BLENDER_EXECUTABLE AND TARGET tfwarp_python)
  add_test(NAME blender_addon
           COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --python-use-system-env --python-exit-code 1
                   --python ${PROJECT_SOURCE_DIR}/tests/blender/test_tfwarp_blender.py)
  set_tests_properties(blender_addon PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TFWARP_CLI=$<TARGET_FILE:tfwarp>")
endif()
