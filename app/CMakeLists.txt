file(GLOB DEMCRETE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(demcrete ${DEMCRETE_APP_SOURCES})
target_link_libraries(demcrete PRIVATE demcrete_lib CLI11::CLI11)
target_compile_definitions(demcrete PRIVATE DEMCRETE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
