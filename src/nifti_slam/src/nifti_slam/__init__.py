"""ROS-free helpers of nifti_slam: SLAM evaluation metrics."""
