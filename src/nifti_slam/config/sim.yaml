# Overrides of slam.yaml for the simulator's ideal laser (launch/sim_slam.launch loads them).
# Chosen with tests/bench/slam_sim.py (3 seeds, both worlds); see the README's figures.
pf_algorithm: 0          # standard proposal: the ICP proposal drifts in the simulator's long corridors
particles: 30
likelihood_std_hit: 0.2  # m
beam_upsampling: 8       # compensates MRPT's grid-insertion beam-angle mismatch
