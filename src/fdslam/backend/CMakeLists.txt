fdslam_module(backend PUBLIC fdslam::core Ceres::ceres)
