# `import volskin`: the pybind11 module (Debian: pybind11-dev, python3-pybind11)
# against Debian's Python 3 (/usr/bin/python3 where it exists: Blender 3.4 of
# Debian runs on it). Built into build/python (PYTHONPATH=build/python);
# cmake --install puts it in VOLSKIN_PYTHON_INSTALL_DIR (relative to the prefix).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
# AUTO (scripts/test.sh): built where Python's headers and pybind11 are found.
if(VOLSKIN_PYTHON STREQUAL "AUTO")
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "volskin: no Python module (needs python3-dev, pybind11-dev): its tests are skipped")
    return()
  endif()
else()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

# The module links the static library into a shared object: position independent.
set_target_properties(volskin PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(volskin_python MODULE
  module.cpp baker.cpp options.cpp errors.cpp convert.cpp)
set_target_properties(volskin_python PROPERTIES OUTPUT_NAME volskin
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
# The Baker's insides use the private Skinner and frame grid (baker.h).
target_include_directories(volskin_python PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_link_libraries(volskin_python PRIVATE volskin)
target_compile_options(volskin_python PRIVATE -Wall -Wextra)

set(VOLSKIN_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the volskin module (relative: under the prefix; Debian's python3 looks in /usr/local/lib/python3.X/dist-packages)")
install(TARGETS volskin_python LIBRARY DESTINATION ${VOLSKIN_PYTHON_INSTALL_DIR} COMPONENT python)

set(VOLSKIN_PYTHON_EXE ${Python_EXECUTABLE} CACHE INTERNAL "The Python the module is built for")
