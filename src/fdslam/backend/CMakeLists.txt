fdslam_module(backend PUBLIC fdslam::core fdslam::features Ceres::ceres)
