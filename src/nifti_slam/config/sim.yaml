# Overrides of slam.yaml for the simulator's ideal laser (launch/sim_slam.launch loads them; tests/bench/slam_sim.py
# reads them too). Chosen with tests/bench/slam_sim.py (3 seeds, both worlds); see the README's figures.
# Only SLAM core options here (the bench hands every key to carmen_slam).
pf_algorithm: 2          # the optimal proposal with odometry fusion, as in slam.yaml (MRPT's own proposal
odometry_fusion: 1       # slides along the office corridor: 0.23 m ATE RMS there)
refine_iterations: 5
scan_point_std: 0.1      # m (0.05, measured before the first-scan change: office 0.107 m, tunnel 0.041 m)
particles: 30
likelihood_std_hit: 0.2  # m
beam_upsampling: 1       # the matcher gets the real beams (8: office 0.121 m, tunnel 0.045 m) ...
insertion_upsampling: 8  # ... the grids a copy with 8 slots a beam: free space between far beams (nav_sim.test
                         # found its goal blocked without)
