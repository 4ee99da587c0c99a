# The Python package `adrcert` (docs/python.md): build/python/adrcert/, the extension
# `_core` (pybind11) beside the package's Python files, built against Debian's
# /usr/bin/python3 (pybind11-dev, python3-dev, python3-numpy). `cmake --install` installs
# the package into ADRCERT_PYTHON_INSTALL_DIR; `pip install .` (setup.py) drives this same
# build.
# Debian's interpreter (with numpy), not another python3 that may come first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

set(ADRCERT_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/adrcert)
pybind11_add_module(adrcert_python MODULE adrcert_module.cc python_json.cc)
set_target_properties(adrcert_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${ADRCERT_PACKAGE_DIR})
target_link_libraries(adrcert_python PRIVATE adrcert::adrcert nlohmann_json::nlohmann_json
                      adrcert_warnings)

# The package's Python files, copied beside the extension whenever they change (so that
# PYTHONPATH=build/python imports the same package that is installed).
set(ADRCERT_PACKAGE_FILES __init__.py __main__.py _core.pyi _report.py _sweep.py py.typed)
set(ADRCERT_PACKAGE_COPIES)
foreach(f IN LISTS ADRCERT_PACKAGE_FILES)
  add_custom_command(OUTPUT ${ADRCERT_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/adrcert/${f} ${ADRCERT_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adrcert/${f}
    COMMENT "adrcert package: ${f}" VERBATIM)
  list(APPEND ADRCERT_PACKAGE_COPIES ${ADRCERT_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(adrcert_python_files DEPENDS ${ADRCERT_PACKAGE_COPIES})
add_dependencies(adrcert_python adrcert_python_files)
set(ADRCERT_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")

# Where `cmake --install` puts the package, relative to the prefix: on Debian
# lib/python3.X/dist-packages, which /usr/bin/python3 searches under both /usr/local (the
# default prefix) and /usr; elsewhere the interpreter's own site-packages layout.
if(NOT DEFINED ADRCERT_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c [=[
import sys, sysconfig
if "deb_system" in sysconfig.get_scheme_names():
    path = "lib/python%d.%d/dist-packages" % sys.version_info[:2]
else:
    path = sysconfig.get_path("platlib", "posix_prefix", vars={"base": "", "platbase": ""})
sys.stdout.write(path.lstrip("/"))]=]
    OUTPUT_VARIABLE ADRCERT_PYTHON_DEFAULT_DIR RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR ADRCERT_PYTHON_DEFAULT_DIR STREQUAL "")
    set(ADRCERT_PYTHON_DEFAULT_DIR lib/python3/dist-packages)
  endif()
endif()
set(ADRCERT_PYTHON_INSTALL_DIR "${ADRCERT_PYTHON_DEFAULT_DIR}" CACHE STRING
    "Where cmake --install puts the Python package adrcert, relative to the prefix")
install(TARGETS adrcert_python LIBRARY DESTINATION ${ADRCERT_PYTHON_INSTALL_DIR}/adrcert
        COMPONENT python)
list(TRANSFORM ADRCERT_PACKAGE_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/adrcert/
     OUTPUT_VARIABLE ADRCERT_PACKAGE_SOURCES)
install(FILES ${ADRCERT_PACKAGE_SOURCES} DESTINATION ${ADRCERT_PYTHON_INSTALL_DIR}/adrcert
        COMPONENT python)
