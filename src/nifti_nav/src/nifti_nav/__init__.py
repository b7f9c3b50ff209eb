"""NIFTi navigation: ROS-free core (costmap, A* planner, frontiers, path follower, motion primitives)."""
