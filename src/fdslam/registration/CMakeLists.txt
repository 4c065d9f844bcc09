# Registration of two views by 3-D keypoints: the keypoint interface, descriptor matching, RANSAC absolute
# orientation, and the ORB method. The front-end's feature check, relocalisation and place use it.
fdslam_module(registration PUBLIC fdslam::core fdslam::features opencv_core)
