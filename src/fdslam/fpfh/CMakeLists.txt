# The FPFH baseline (Open3D), apart so that only what compares against it links Open3D.
fdslam_module(fpfh PUBLIC fdslam::registration PRIVATE Open3D::Open3D)
