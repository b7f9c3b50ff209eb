# nifti_slam defaults for a real 180 degree SICK LMS laser, tuned on the MIT CSAIL log (tests/bench/slam_csail.py).
# Every key is a node parameter; the README documents each one. The simulator adds config/sim.yaml.
particles: 15
pf_algorithm: 2            # Grisetti's ICP-based optimal proposal ...
odometry_fusion: 1         # ... run by the core, with the odometry motion model as a prior (MRPT's samples
refine_iterations: 5       # from the ICP match alone): point-to-line Gauss-Newton from the ICP match
scan_point_std: 0.05       # m
resampling_method: 0
resample_ess_threshold: 0.5
linear_update: 0.5
angular_update: 0.25
temporal_update: -1.0
odometry_jump_limit: 3.0   # m
exact_insertion_angles: 1  # grid insertion at the true beam angles (MRPT's own is off by up to one beam)
beam_upsampling: 1         # > 1 hurts the real laser (ICP on interpolated points)
resolution: 0.07
initial_half_size: 10.0
max_insertion_range: 30.0
map_update_interval: 2.0
transform_publish_period: 0.05
