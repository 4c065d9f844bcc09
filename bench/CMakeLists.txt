# Benchmarks (Release), built by `make bench`.
add_executable(bench_tsdf_vs_open3d EXCLUDE_FROM_ALL tsdf_vs_open3d.cpp open3d_tsdf.cpp)
target_link_libraries(bench_tsdf_vs_open3d PRIVATE fdslam::map fdslam::eval fdslam::io CLI11::CLI11 Open3D::Open3D)
target_compile_definitions(bench_tsdf_vs_open3d PRIVATE FDSLAM_DATA_DIR="${FDSLAM_DATA_DIR}")
fdslam_warnings(bench_tsdf_vs_open3d)

add_executable(bench_descriptors EXCLUDE_FROM_ALL place/bench_descriptors.cpp)
target_link_libraries(bench_descriptors PRIVATE fdslam::place fdslam::eval fdslam::io CLI11::CLI11)
target_compile_definitions(bench_descriptors PRIVATE FDSLAM_DATA_DIR="${FDSLAM_DATA_DIR}")
fdslam_warnings(bench_descriptors)

add_executable(bench_volume_codec EXCLUDE_FROM_ALL map/bench_volume_codec.cpp)
target_link_libraries(bench_volume_codec PRIVATE fdslam::map fdslam::io CLI11::CLI11)
target_compile_definitions(bench_volume_codec PRIVATE FDSLAM_DATA_DIR="${FDSLAM_DATA_DIR}")
fdslam_warnings(bench_volume_codec)

# Integration and ray-casting on the real 7-Scenes RedKitchen frames (not in `make bench`):
#   cmake --build build --target bench_tsdf && build/bench/bench_tsdf [data folder] [frames]
add_executable(bench_tsdf EXCLUDE_FROM_ALL map/bench_tsdf.cpp)
target_link_libraries(bench_tsdf PRIVATE fdslam::map fdslam::io CLI11::CLI11)
target_compile_definitions(bench_tsdf PRIVATE FDSLAM_DATA_DIR="${FDSLAM_DATA_DIR}")
fdslam_warnings(bench_tsdf)

# The frame-to-frame tracking runner: the real-data accuracy tests (tests/odometry) and its benchmark share it.
add_library(fdslam_frame_to_frame STATIC odometry/frame_to_frame.cpp)
target_include_directories(fdslam_frame_to_frame PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/odometry)
target_link_libraries(fdslam_frame_to_frame PUBLIC fdslam::odometry fdslam::io PRIVATE spdlog::spdlog)
fdslam_warnings(fdslam_frame_to_frame)

add_executable(bench_frame_to_frame EXCLUDE_FROM_ALL odometry/bench_frame_to_frame.cpp)
target_link_libraries(bench_frame_to_frame PRIVATE fdslam_frame_to_frame CLI11::CLI11 TBB::tbb)
target_compile_definitions(bench_frame_to_frame PRIVATE FDSLAM_DATA_DIR="${FDSLAM_DATA_DIR}")
fdslam_warnings(bench_frame_to_frame)
