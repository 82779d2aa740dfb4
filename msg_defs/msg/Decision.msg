# A keeper's macro action for the cycle its AgentState asked for, on /keepaway/<agent>/decision.

uint8 ACTION_HOLD=0             # HoldBall; k > 0 is PassBall(k), the k-th closest teammate

uint32 episode                  # echoes AgentState.episode
uint32 cycle                    # echoes AgentState.cycle
string agent                    # agent id, e.g. "keeper_0"
uint8 action                    # 0 = hold, k = pass to the k-th closest teammate (1..n-1)
