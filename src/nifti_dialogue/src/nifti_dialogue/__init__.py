"""Operator dialogue of the NIFTi robot (ROS-free core): understanding, grounding, speech in and out."""
