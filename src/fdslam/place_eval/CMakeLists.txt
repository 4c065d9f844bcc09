# Evaluation of place recognition (namespace eval): the frame-pair relocalisation benchmark with its
# methods (ORB, FPFH, learned), the retrieval benchmark, and the fragment data sets that training reads.
# Apart from eval, so that evaluating a run does not link libtorch or Open3D.
fdslam_module(place_eval PUBLIC fdslam::eval fdslam::place fdslam::registration fdslam::fpfh fdslam::training
              PRIVATE nlohmann_json::nlohmann_json)
