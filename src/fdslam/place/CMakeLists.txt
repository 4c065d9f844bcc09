# Place recognition, inference only: sub-map clouds, the learned descriptors (libtorch, private to the
# .cpp files and place/internal/) and the global index. Training is the training module.
fdslam_module(place PUBLIC fdslam::core fdslam::map fdslam::registration PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
target_compile_definitions(fdslam_place PRIVATE FDSLAM_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
