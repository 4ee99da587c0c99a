# The Python module `adrcert` (docs/python.md): build/python/adrcert*.so,
# against Debian's /usr/bin/python3 (pybind11-dev, python3-dev, python3-numpy).
# Debian's interpreter (with numpy), not another python3 that may come first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# The sweep driver is Python (it talks to dask.distributed); it is embedded in the module so
# that the module stays one file.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sweep.py ADRCERT_SWEEP_SOURCE)
configure_file(sweep_source.h.in ${CMAKE_CURRENT_BINARY_DIR}/sweep_source.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/sweep.py)

pybind11_add_module(adrcert_python MODULE adrcert_module.cc python_json.cc)
set_target_properties(adrcert_python PROPERTIES
  OUTPUT_NAME adrcert
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_include_directories(adrcert_python PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(adrcert_python PRIVATE adrcert::adrcert nlohmann_json::nlohmann_json
                      adrcert_warnings)
set(ADRCERT_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")
