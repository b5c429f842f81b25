file(GLOB MIXTOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mixtool ${MIXTOOL_SOURCES})
target_link_libraries(mixtool PRIVATE libmix CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(mixtool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
