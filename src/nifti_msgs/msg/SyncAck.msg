# A participant of the simulator's synchronous mode (rate 0) says how far simulated time may advance
# without it. See src/nifti_sim/README.md, "Synchronous stepping".
string participant    # unique, e.g. the node's name
time stamp            # period > 0: the sim may step up to this time (the participant's next wake-up);
                      # period = 0 (scan participants): the stamp of the last scan it has processed
float64 period        # s between the participant's wake-ups; 0: it consumes every scan
bool leaving          # true: drop it from the barrier now (a clean shutdown)
