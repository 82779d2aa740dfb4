"""Index layout of the flat arrays the numba kernels share (parameters, integer game state, noise).

A game's world is four arrays: ``pos`` and ``vel`` (P+1, 2) with keepers 0..n-1, takers
n..n+m-1 and the ball last; ``body`` (P,) body angles in radians; ``ist`` (int64) below.
Each player's world model (perception.py) is five more: ``wpos``/``wvel`` (P, P+1, 2),
``wbody`` (P, P), ``wconf`` (P, P+1) and ``wphase`` (P,) int64, and its localisation
particles ``wloc`` (P, perception.LOC_SIZE); row a is player a's belief,
laid out like the world, so ``wpos[a]`` can be passed wherever a skill takes ``pos``.
Module-level ints are compile-time constants inside ``@njit`` code.
"""

# ---- float parameter vector ``pr`` (built by params.pack_params) ----
BALL_SIZE = 0
PLAYER_SIZE = 1
BALL_DECAY = 2
PLAYER_DECAY = 3
BALL_RAND = 4
PLAYER_RAND = 5
BALL_SPEED_MAX = 6
BALL_ACCEL_MAX = 7
PLAYER_SPEED_MAX = 8
PLAYER_ACCEL_MAX = 9
KICKABLE_MARGIN = 10
KICK_POWER_RATE = 11
DASH_POWER_RATE = 12
KICK_RAND = 13
INERTIA_MOMENT = 14
MIN_POWER = 15
MAX_POWER = 16
MIN_MOMENT = 17
MAX_MOMENT = 18
EFFORT = 19
COLLISIONS = 20
# keepaway framework (referee + skills)
TAKE_CYCLES = 21
HOLD_TAKER_DIST = 22
HOLD_ANGLE_DEG = 23
HOLD_KICK_RATIO = 24
PASS_END_SPEED = 25
GETOPEN_GRID = 26
GETOPEN_BORDER = 27
GETOPEN_LANE = 28
GETOPEN_STAY = 29
MARK_DIST = 30
N_INTERCEPTORS = 31
RESET_CORNER_SPREAD = 32
RESET_CENTRE_SPREAD = 33
RESET_BALL_INSET = 34
TAKER_HOLD_KICK_RATIO = 35
HOLD_STILL_DIST = 36
# derived / task
KICKABLE_DIST = 37
HALF_REGION = 38
# fidelity switches (params.py): kick noise 0 = v9 / 1 = v12, movement noise 0 = axis / 1 = polar
KICK_NOISE = 39
MOVEMENT_NOISE = 40
MIN_DASH_POWER = 41
MAX_DASH_POWER = 42
SERVER_REFEREE = 43
# UT Keepaway skill switches and PlayerSettings constants (params.KeepawayParams)
UT_PASS = 44
UT_HOLD = 45
UT_MOVE = 46
UT_INTERCEPT = 47
UT_FOLLOW_THROUGH = 48
UT_TAKERS = 49
WHEN_TO_TURN_DEG = 50
WHEN_TO_KICK = 51
WHEN_TO_INTERCEPT = 52
TAKER_RUSH_HELD_BALL = 53
# perception (perception.py): PERCEPTION_FULL / PERCEPTION_SERVER / PERCEPTION_EXACT
PERCEPTION = 54
SEE_NOISE_OFF = 55        # = cycle_noise_size: where a cycle's see uniforms start
RESET_SEE_NOISE_OFF = 56  # = reset_noise_size: where a reset's see uniforms start
UT_INTERCEPT_CLOSE = 57
WM_COLLISION = 58        # perception.py: UT collision detection after sense_body
WM_LOCALISATION = 59     # perception.py: UT particle-filter localisation from the flags
UT_INT_COMMANDS = 60     # cycle.py: the UT players send whole-number command arguments
UT_FASTEST_WITH_TAKERS = 61  # behaviour.py: takers counted in the keepers' "fastest"
UT_SAY_HEAR = 62         # hear.py: the UT players' say / hear messages (BallInfo)
STAMINA = 63             # stamina.py: the server's stamina, effort and recovery (ServerParams)
STAMINA_MAX = 64
STAMINA_INC_MAX = 65
EXTRA_STAMINA = 66
STAMINA_CAPACITY = 67
RECOVER_DEC_THR = 68
RECOVER_DEC = 69
RECOVER_MIN = 70
EFFORT_DEC_THR = 71
EFFORT_DEC = 72
EFFORT_MIN = 73
EFFORT_INC_THR = 74
EFFORT_INC = 75
RESET_KEEPS_BODY = 76     # referee.py: the reset leaves body angles (Player::place)
UT_RESET_EPISODE = 77     # perception.py / behaviour.py: world models forget at a reset
N_PARAMS = 78

# ---- integer game state ``ist`` ----
CYCLE = 0          # cycles played in this episode
TAKE_COUNT = 1     # consecutive cycles a taker has had the ball kickable
PASSER = 2         # keeper following a pass through, -1 if none
PASS_TARGET = 3    # its target keeper (UT follow-through: the pass action k), -1 if none
DONE = 4           # 1 once the episode ended
END_REASON = 5     # END_NONE / END_BALL_OUT / END_TAKEN
EPISODE = 6        # episode index (0 = first)
TOTAL_CYCLES = 7   # cycles over all episodes
LAST_DEC = 8       # n entries: cycle of each keeper's last decision, -1 if none yet


def decide_offset(n_keepers: int) -> int:
    """Start of the n-entry deciding mask (1 = must choose a macro action this cycle)."""
    return LAST_DEC + n_keepers


def ist_size(n_keepers: int) -> int:
    """Length of ``ist`` for n keepers."""
    return LAST_DEC + 2 * n_keepers


PERCEPTION_FULL = 0    # every player's world model is the true state, every cycle
PERCEPTION_SERVER = 1  # see/sense_body as the soccer server sends them, quantised
PERCEPTION_EXACT = 2   # the server's timing and prediction, values not quantised
PERCEPTION_MODES = {"full": PERCEPTION_FULL, "server": PERCEPTION_SERVER,
                    "exact": PERCEPTION_EXACT}

END_NONE = 0
END_BALL_OUT = 1
END_TAKEN = 2
END_REASONS = (None, "ball_out", "taken")


# ---- uniforms in [0, 1) drawn per cycle / per reset (see noise.py) ----
def cycle_noise_size(n_keepers: int, n_takers: int) -> int:
    """Per cycle: ball 2, each player 2 (movement) + 1 (turn), one per keeper for kernel random,
    then 2 per player for kick noise (kick_noise_offset), drawn whether or not anyone kicks."""
    players = n_keepers + n_takers
    return 2 + 3 * players + n_keepers + 2 * players


def kick_noise_offset(n_keepers: int, n_takers: int) -> int:
    """Start of the 2-per-player kick-noise uniforms within a cycle's block."""
    return 2 + 3 * (n_keepers + n_takers) + n_keepers


def reset_noise_size(n_keepers: int, n_takers: int) -> int:
    """Per reset: the corner rotation, then 2 per player."""
    return 1 + 2 * (n_keepers + n_takers)


def see_noise_size(n_keepers: int, n_takers: int, perception: int) -> int:
    """Per cycle, after cycle_noise_size: the server's far-object decisions of the sees, per
    observer 1 for the ball and 2 (team, number) per other player; none in full-state mode."""
    if perception == PERCEPTION_FULL:
        return 0
    p = n_keepers + n_takers
    return p * (2 * p - 1)


def reset_see_noise_size(n_keepers: int, n_takers: int, perception: int) -> int:
    """Per reset, after reset_noise_size: the first state's see decisions, then one see phase
    per player (used in the game's first episode only: players connect once)."""
    if perception == PERCEPTION_FULL:
        return 0
    return see_noise_size(n_keepers, n_takers, perception) + n_keepers + n_takers


def game_noise_sizes(n_keepers: int, n_takers: int, perception: int) -> tuple[int, int]:
    """(uniforms per cycle, uniforms per reset) of a game with this perception mode."""
    return (cycle_noise_size(n_keepers, n_takers)
            + see_noise_size(n_keepers, n_takers, perception),
            reset_noise_size(n_keepers, n_takers)
            + reset_see_noise_size(n_keepers, n_takers, perception))
