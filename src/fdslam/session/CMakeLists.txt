fdslam_module(session PUBLIC fdslam::pipeline fdslam::eval fdslam::report fdslam::io nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog)
