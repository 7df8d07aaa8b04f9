# The Python module `demcrete` (docs/python.md): thin bindings over demcrete_lib,
# built into build/python/ so that PYTHONPATH=build/python finds it.
pybind11_add_module(demcrete_python MODULE
  module.cpp scenario_bindings.cpp simulation_bindings.cpp formula_bindings.cpp)
set_target_properties(demcrete_python PROPERTIES
  OUTPUT_NAME demcrete
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(demcrete_python PRIVATE demcrete_lib)
target_compile_definitions(demcrete_python PRIVATE DEMCRETE_VERSION="${PROJECT_VERSION}")

# cmake --install: into the interpreter's site-packages under the install prefix.
set(DEMCRETE_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS demcrete_python LIBRARY DESTINATION ${DEMCRETE_PYTHON_INSTALL_DIR})

if(DEMCRETE_TESTS)
  # One ctest test per file, run by pytest (tests/run_pytest.py skips, exit 77,
  # where pytest or numpy is missing).
  file(GLOB DEMCRETE_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(script ${DEMCRETE_PYTHON_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_pytest.py ${script})
    set_tests_properties(python.${name} PROPERTIES
      LABELS python SKIP_RETURN_CODE 77 TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DEMCRETE_BINARY=$<TARGET_FILE:demcrete>;DEMCRETE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
