# Training of the descriptor network (fdslam train): sampling, losses, checkpoints, the loop. Apart from
# place, so that the runtime does not carry it; it reads place's network through place/internal/.
fdslam_module(training PUBLIC fdslam::place PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
