# python: the tfwarp module (pybind11 over the public interface), built whenever Debian's
# pybind11 and the system Python are found. The system interpreter is used, not whichever
# python3 is first on PATH: Debian's has numpy, and Blender runs the same Python 3.11.
# Under the sanitizers the module would need their runtime loaded before the interpreter
# starts; the sanitizer builds test the engine through the C++ tests instead.
if(TFWARP_SANITIZE OR TFWARP_TSAN)
  message(STATUS "tfwarp: sanitizer build; the Python module is not built")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "tfwarp: pybind11 or Python 3 not found; the Python module is not built")
  return()
endif()

set(TFWARP_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where the tfwarp Python package is installed, relative to the prefix")

# The package in the build tree: build/python/tfwarp/{__init__.py, _tfwarp.*.so}.
set(PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/tfwarp)
# NO_EXTRAS: no link-time optimisation of the bindings (it only slows the link).
pybind11_add_module(tfwarp_python NO_EXTRAS
  arrays.cpp
  audio_bindings.cpp
  module.cpp
  motion_bindings.cpp)
set_target_properties(tfwarp_python PROPERTIES OUTPUT_NAME _tfwarp LIBRARY_OUTPUT_DIRECTORY ${PACKAGE_DIR})
target_link_libraries(tfwarp_python PRIVATE tfwarp_library)
configure_file(tfwarp/__init__.py ${PACKAGE_DIR}/__init__.py COPYONLY)

# Installed beside the package's other files, libtfwarp.so found from there.
file(RELATIVE_PATH PYTHON_TO_LIB /${TFWARP_PYTHON_INSTALL_DIR}/tfwarp /${CMAKE_INSTALL_LIBDIR})
set_target_properties(tfwarp_python PROPERTIES INSTALL_RPATH "$ORIGIN/${PYTHON_TO_LIB}")
install(TARGETS tfwarp_python LIBRARY DESTINATION ${TFWARP_PYTHON_INSTALL_DIR}/tfwarp COMPONENT python)
install(FILES tfwarp/__init__.py DESTINATION ${TFWARP_PYTHON_INSTALL_DIR}/tfwarp COMPONENT python)

if(TFWARP_TESTS)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TFWARP_CLI=$<TARGET_FILE:tfwarp>")
endif()
