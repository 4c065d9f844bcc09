fdslam_module(pipeline PUBLIC fdslam::core fdslam::io fdslam::map fdslam::odometry fdslam::backend
              fdslam::registration fdslam::place PRIVATE nlohmann_json::nlohmann_json PkgConfig::XXHASH PkgConfig::ZSTD
              spdlog::spdlog)
