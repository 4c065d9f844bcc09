fdslam_module(eval PUBLIC fdslam::core fdslam::io fdslam::place PRIVATE nanoflann::nanoflann nlohmann_json::nlohmann_json)
