# The engine is a library; the CLI, tests and benchmarks are thin users of it.
file(GLOB_RECURSE DEMCRETE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(demcrete_lib STATIC ${DEMCRETE_SOURCES})
target_include_directories(demcrete_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(DEMCRETE_PYTHON)
  # Linked into the Python module, a shared object. Without semantic
  # interposition the compiler inlines as it does for the program (Debian's
  # compiler makes position-independent executables already): the same code.
  set_target_properties(demcrete_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(demcrete_lib PRIVATE -fno-semantic-interposition)
endif()
target_link_libraries(demcrete_lib PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
                      nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
# Checkpoints (io/checkpoint.cpp): Debian's libhdf5-dev, the C API.
target_include_directories(demcrete_lib PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(demcrete_lib PRIVATE ${HDF5_DEFINITIONS} DEMCRETE_VERSION="${PROJECT_VERSION}")
target_link_libraries(demcrete_lib PUBLIC ${HDF5_C_LIBRARIES})
# The VTK snapshots' compression (io/vtk.cpp): Debian's zlib1g-dev.
target_link_libraries(demcrete_lib PUBLIC ZLIB::ZLIB)
# Several ranks (core/comm.cpp, docs/parallel.md): Debian's OpenMPI.
if(DEMCRETE_WITH_MPI)
  target_link_libraries(demcrete_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(demcrete_lib PUBLIC DEMCRETE_WITH_MPI)
endif()
# The scenario `demcrete run` runs with no argument is examples/impact-reference.toml
# itself, compiled in at build time (again whenever the file changes).
set(DEMCRETE_DEFAULT_SCENARIO ${PROJECT_SOURCE_DIR}/examples/impact-reference.toml)
set(DEMCRETE_DEFAULT_SCENARIO_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scenario_toml.cpp)
add_custom_command(
  OUTPUT ${DEMCRETE_DEFAULT_SCENARIO_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${DEMCRETE_DEFAULT_SCENARIO} -DOUTPUT=${DEMCRETE_DEFAULT_SCENARIO_SOURCE}
          -DSYMBOL=default_scenario -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${DEMCRETE_DEFAULT_SCENARIO} ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding examples/impact-reference.toml as the default scenario"
  VERBATIM)
target_sources(demcrete_lib PRIVATE ${DEMCRETE_DEFAULT_SCENARIO_SOURCE})
