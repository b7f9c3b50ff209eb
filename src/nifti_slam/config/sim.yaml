# Overrides of slam.yaml for the simulator's ideal laser (launch/sim_slam.launch loads them).
# Chosen with tests/bench/slam_sim.py (3 seeds, both worlds); see the README's figures.
pf_algorithm: 0          # standard proposal: MRPT's ICP proposal (no odometry in its weights) slides along the
                         # simulator's long office corridor (0.23 m ATE RMS there)
particles: 30
likelihood_std_hit: 0.2  # m
beam_upsampling: 8       # denser scans for the standard proposal (the beam-angle mismatch it once compensated
                         # is fixed by exact_insertion_angles)
