"""ROS-free helpers of the cross-package integration tests."""
