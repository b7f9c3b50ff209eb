# nifti_toposeg parameters shared by the map_nodes nodelet and the toposeg node (launch/toposeg.launch loads
# this file into both). Every key and its default: nifti_toposeg.SegmentationParams and the package README.
node_size: 0.5           # m; 0.5 keeps 0.8-1 m doors as free nodes
free_threshold: 50       # cell free when 0 <= value < 50: nifti_slam marks a cell seen free once at 40
occupied_threshold: 65
min_free_fraction: 0.5
obs_threshold: 4.0       # m^2 of changed free nodes before re-segmenting (Liu et al.'s Obs_t)
k_mode: hierarchical     # fixed | eigengap | hierarchical
recluster: window        # re-cluster the changed part (window_radius), keep moved borders (stick_share); see the README
merge_hysteresis: 0.15   # two regions of the last output merge only across a passage 15 % wider than the merge criteria ask
sticky_ids: false
