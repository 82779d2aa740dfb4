# One agent's view of one simulated Keepaway cycle (100 ms), published on /keepaway/<agent>/state.

uint8 END_NONE=0          # the episode goes on
uint8 END_BALL_OUT=1      # the ball left the region
uint8 END_TAKEN=2         # a taker controlled the ball for 4 consecutive cycles

builtin_interfaces/Time stamp   # simulated time since the run started (cycles x 100 ms)
uint32 episode                  # episode number, from 0
uint32 cycle                    # cycle within the episode, from 0
string agent                    # agent id, e.g. "keeper_0"

uint8 num_keepers               # task: keepers (n)
uint8 num_takers                # task: takers (m)
float32 region_size_m           # task: side of the square region centred on the origin, metres

# The 4n+2m-3 Keepaway state variables (13 for 3v2, 19 for 4v3) with this agent as K1, in the
# reference order (distances in metres, angles in degrees).
float64[] state

bool must_decide                # true: this agent can kick and must publish a Decision now
uint32 reward                   # cycles since this agent's previous decision in this episode
uint8 end_reason                # END_* above; not END_NONE on the episode's last cycle
