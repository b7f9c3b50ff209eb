# nifti_slam defaults for a 180 degree, 30 m laser (the simulator's and the NIFTi robot's SICK LMS).
# Every key is a node parameter; the README documents each one.
pf_algorithm: 2            # Grisetti's ICP-based optimal proposal
resampling_method: 0
resample_ess_threshold: 0.5
linear_update: 0.5
angular_update: 0.25
temporal_update: -1.0
resolution: 0.07
initial_half_size: 10.0
max_insertion_range: 30.0
map_update_interval: 2.0
transform_publish_period: 0.05
