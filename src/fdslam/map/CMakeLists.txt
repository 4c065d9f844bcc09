fdslam_module(map PUBLIC fdslam::core fdslam::io PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::XXHASH)

# Benchmark on the real 7-Scenes RedKitchen frames; not built by default:
#   cmake --build build --target bench_tsdf -j1 && build/src/fdslam/map/bench_tsdf [data folder] [frames]
add_executable(bench_tsdf EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/bench/map/bench_tsdf.cpp)
target_link_libraries(bench_tsdf PRIVATE fdslam::map fdslam::io CLI11::CLI11)
target_compile_definitions(bench_tsdf PRIVATE FDSLAM_DATA_DIR="${FDSLAM_DATA_DIR}")
fdslam_warnings(bench_tsdf)
