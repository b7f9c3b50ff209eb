"""NIFTi 2D world simulator: ROS-free core (world loading, motion, sensors) used by the sim node."""
