"""Logic-based task planning and execution monitoring: the Prolog engine bridge and its ROS-free helpers."""
