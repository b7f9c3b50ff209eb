"""Object detection on the omnidirectional camera and 3D localization from bearings (ROS-free core)."""
