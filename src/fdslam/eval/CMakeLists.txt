fdslam_module(eval PUBLIC fdslam::core fdslam::io PRIVATE nanoflann::nanoflann nlohmann_json::nlohmann_json)
