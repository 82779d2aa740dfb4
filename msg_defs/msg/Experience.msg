# One SMDP experience tuple of one keeper, on /keepaway/<agent>/experience.
# Tuples form a trajectory: each decision gives (state, action) and the reward received since the
# agent's previous decision; the episode end gives one terminal tuple with the final reward. The
# return of decision i is the sum of the rewards of the later tuples of that agent's episode.

builtin_interfaces/Time stamp   # simulated time of the decision
string agent                    # agent id, e.g. "keeper_0"
uint32 episode                  # episode number, from 0
uint32 cycle                    # cycle within the episode of the decision (or of the end)

string task                     # task name, e.g. "3v2"
uint8 num_keepers               # keepers (n)
uint8 num_takers                # takers (m)
float32 region_size_m           # side of the square region, metres

string representation           # name of the representation that acted, e.g. "cmac"
float64[] state                 # the state variables (metres, degrees); empty when terminal
int16 action                    # the chosen macro action; -1 when terminal
uint32 reward                   # cycles since this agent's previous decision (0 at its first one)
bool terminal                   # true: the episode ended; reward is the final reward
float64[] q_values              # Q(state, a) for every action in cycles; empty if none
float64 q_chosen                # Q(state, action) in cycles; NaN where the representation has none
