"""The mission as a whole, scored against ground truth (ROS-free cores): figures and the mission report."""
