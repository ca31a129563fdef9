# app/python: the Python module `latentwalk`, bindings of the planner library and of the
# wiring the command-line tool uses (app/common), built into build/python/latentwalk*.so.
# Wiring only: every computation is the library's own. Debian's python3 is used (its numpy
# and pytest are Debian packages), whatever python3 comes first on the PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(latentwalk_python MODULE NO_EXTRAS
  latentwalk_module.cpp
  numpy_conversions.cpp
  robot_bindings.cpp
  model_bindings.cpp
  walk_bindings.cpp
  push_bindings.cpp)
target_link_libraries(latentwalk_python PRIVATE latentwalk_app_common latentwalk_planner latentwalk_warnings nlohmann_json::nlohmann_json)
set_target_properties(latentwalk_python PROPERTIES OUTPUT_NAME latentwalk LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
set(LATENTWALK_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "python3 the module is built for")
