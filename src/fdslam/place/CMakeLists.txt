# Place recognition: sub-map clouds, descriptors (learned with libtorch; ORB and FPFH baselines),
# correspondences and RANSAC absolute orientation. libtorch and Open3D stay private to the .cpp files.
fdslam_module(place PUBLIC fdslam::core fdslam::map fdslam::features PRIVATE ${TORCH_LIBRARIES} Open3D::Open3D nlohmann_json::nlohmann_json)
target_compile_definitions(fdslam_place PRIVATE FDSLAM_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
