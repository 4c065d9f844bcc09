fdslam_module(map PUBLIC fdslam::core fdslam::io PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::XXHASH)
