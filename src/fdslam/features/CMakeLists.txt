fdslam_module(features PUBLIC fdslam::core opencv_features2d)
