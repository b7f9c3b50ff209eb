# Overrides of slam.yaml for the simulator (launch/sim_slam.launch loads them; tests/bench/slam_sim.py reads them
# too). Chosen with tests/bench/slam_sim.py --seeds 0,1,2,3,4,5 (both worlds); see the README's figures.
# Only SLAM core options here (the bench hands every key to carmen_slam).
particles: 30            # 15 (slam.yaml): office 0.064 m against 0.043 m
beam_upsampling: 1       # the matcher gets the real beams ...
insertion_upsampling: 8  # ... the grids a copy with 8 slots a beam: free space between far beams (nav_sim.test
                         # found its goal blocked without)
