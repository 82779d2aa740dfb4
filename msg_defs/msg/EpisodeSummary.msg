# The end of one Keepaway episode, on /keepaway/episodes.

uint8 END_BALL_OUT=1            # the ball left the region
uint8 END_TAKEN=2               # a taker controlled the ball for 4 consecutive cycles

builtin_interfaces/Time stamp   # simulated time at the episode's end
uint32 episode                  # episode number, from 0
uint32 duration_cycles          # episode length in 100 ms cycles
float64 duration_s              # episode length in seconds (the hold time)
uint8 end_reason                # END_* above
uint64 total_cycles             # cycles simulated since the run started

uint8 num_keepers               # keepers (n)
uint8 num_takers                # takers (m)
float32 region_size_m           # side of the square region, metres
