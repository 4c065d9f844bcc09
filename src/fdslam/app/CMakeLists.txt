# The CLI's commands live in a library so tests can drive them; main.cpp is the thin executable.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM app_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(fdslam_app STATIC ${app_sources})
add_library(fdslam::app ALIAS fdslam_app)
target_include_directories(fdslam_app PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fdslam_app PUBLIC fdslam::session fdslam::pipeline fdslam::place fdslam::eval fdslam::place_eval fdslam::training fdslam::report fdslam::sim fdslam::io CLI11::CLI11 spdlog::spdlog TBB::tbb
                                        yaml-cpp nlohmann_json::nlohmann_json)
fdslam_warnings(fdslam_app)

add_executable(fdslam main.cpp)
target_link_libraries(fdslam PRIVATE fdslam::app)
fdslam_warnings(fdslam)
target_compile_definitions(fdslam_app PRIVATE FDSLAM_VERSION="${PROJECT_VERSION}")
