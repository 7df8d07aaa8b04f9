# The engine is a library; the CLI, tests and benchmarks are thin users of it.
file(GLOB_RECURSE DEMCRETE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(demcrete_lib STATIC ${DEMCRETE_SOURCES})
target_include_directories(demcrete_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(demcrete_lib PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
                      nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
# Checkpoints (io/checkpoint.cpp): Debian's libhdf5-dev, the C API.
target_include_directories(demcrete_lib PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(demcrete_lib PRIVATE ${HDF5_DEFINITIONS} DEMCRETE_VERSION="${PROJECT_VERSION}")
target_link_libraries(demcrete_lib PUBLIC ${HDF5_C_LIBRARIES})
