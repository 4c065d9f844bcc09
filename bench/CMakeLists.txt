# Benchmarks (Release). The Open3D comparison is optional: it is built only when Open3D 0.16.1 is installed
# (scripts/install_deps.sh --optional installs libopen3d-dev).
find_package(Open3D 0.16.1 QUIET)
if(Open3D_FOUND)
  add_executable(bench_tsdf_vs_open3d EXCLUDE_FROM_ALL tsdf_vs_open3d.cpp open3d_tsdf.cpp)
  target_link_libraries(bench_tsdf_vs_open3d PRIVATE fdslam::map fdslam::eval fdslam::io CLI11::CLI11 Open3D::Open3D)
  target_compile_definitions(bench_tsdf_vs_open3d PRIVATE FDSLAM_DATA_DIR="${FDSLAM_DATA_DIR}")
  fdslam_warnings(bench_tsdf_vs_open3d)
else()
  message(STATUS "Open3D 0.16.1 not found: bench_tsdf_vs_open3d is not built")
endif()
