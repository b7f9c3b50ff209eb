# A participant of the simulator's synchronous mode (rate 0) says how far simulated time may advance
# without it. See src/nifti_sim/README.md, "Synchronous stepping".
string participant    # unique, e.g. the node's name (a node with several roles: one name per role)
time stamp            # period > 0: the sim may step up to this time (the participant's next wake-up);
                      # period = 0 (consumers): the stamp of the last item of `product` it has consumed
float64 period        # s between the participant's wake-ups; 0: it consumes every item of `product`
string product        # period = 0: what it consumes: "" or "scan" (the simulator's scans), or a product
                      # another participant announces (e.g. "map")
bool published        # true: not an ack but an announcement: this participant has just published an item of
                      # `product` stamped `stamp`; the sim steps on once every consumer of it has acked it
bool leaving          # true: drop it from the barrier now (a clean shutdown)
