"""Physics and behaviour constants as dataclasses with the published defaults; physics presets.

Source, once for all fields: RoboCup soccer server (rcssserver) version-9 default ``server.conf``
and the UT Austin Keepaway framework (Stone, Sutton, Kuhlmann 2005), as collected in
``shared/reference/keepaway.md``. Distances in metres, speeds in metres per 100 ms cycle.

Presets (``physics_preset(name)``, names in ``PHYSICS_PRESETS``): ``v9`` = the ServerParams
defaults (the server of the paper's era); ``server19`` = rcssserver 19's defaults from its
``src/serverparam.cpp`` (BALL_SPEED_MAX 3.0 "[12.0.0] 2.7 -> 3.0", PLAYER_SPEED_MAX 1.05
"[13.0.0] 1.2 -> 1.05", KICK_RAND 0.1 "[12.0.0] 0.0 -> 0.1", MIN_DASH_POWER 0.0
"[17.0.0] -100.0 -> 0.0") with the kick noise and polar movement noise of ``src/player.cpp`` /
``src/object.cpp`` (since server 12). Everything else Keepaway touches is unchanged between them
(sizes, decays, rands, accel limits, power rates, kickable margin, inertia moment). Stamina is
off in both (ServerParams.stamina False): the Keepaway start script runs the server with
stamina_inc_max 3500 (tjpalmer/keepaway keepaway.sh), so recovery exceeds any dash and
stamina_max never binds; the keepaway referee also restores stamina at every reset. With
``stamina`` on, stamina.py follows the server (both presets carry their stamina constants:
stamina_max 4000 / 8000, extra_stamina 0 / 50, stamina_capacity none / 130600).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from keepaway_sim import layout as L
from keepaway_sim.task import TaskConfig


# string switches of ServerParams and their codes in the kernels' parameter vector
_CHOICES = {"kick_noise": {"v9": 0.0, "v12": 1.0}, "movement_noise": {"axis": 0.0, "polar": 1.0}}


@dataclass(frozen=True)
class ServerParams:
    """Soccer-server physics constants (version-9 defaults)."""

    ball_size: float = 0.085
    """Ball radius (m)."""
    player_size: float = 0.3
    """Player radius (m)."""
    ball_decay: float = 0.94
    """Ball velocity kept per cycle."""
    player_decay: float = 0.4
    """Player velocity kept per cycle."""
    ball_rand: float = 0.05
    """Ball movement noise: uniform +-ball_rand*|v| per component."""
    player_rand: float = 0.1
    """Player movement and turn noise."""
    ball_speed_max: float = 2.7
    """Ball speed limit (m/cycle)."""
    ball_accel_max: float = 2.7
    """Ball acceleration limit (m/cycle^2)."""
    player_speed_max: float = 1.2
    """Player speed limit (m/cycle)."""
    player_accel_max: float = 1.0
    """Player acceleration limit (m/cycle^2)."""
    kickable_margin: float = 0.7
    """Gap between player and ball edges within which the ball can be kicked (m)."""
    kick_power_rate: float = 0.027
    """Ball acceleration per unit kick power."""
    dash_power_rate: float = 0.006
    """Player acceleration per unit dash power."""
    kick_rand: float = 0.0
    """Kick noise factor (0 in v9, 0.1 since server 12); see kick_noise for the formula."""
    kick_noise: str = "v9"
    """Kick noise formula. "v9": uniform +-kick_rand*power/max_power per axis (server 9's
    Player::kick, pfr 8/14/00); "v12": polar, length U(0, kick_rand*power/max_power*(pos_rate +
    speed_rate)) with pos_rate = 0.5 + 0.25*(dir_diff/pi + gap/kickable_margin) and speed_rate =
    0.5 + 0.5*|ball v|/(ball_speed_max*ball_decay), direction U(-pi, pi) (server 12+, akiyama
    2008-01-30)."""
    movement_noise: str = "axis"
    """Movement noise of ball and players. "axis": uniform +-rand*|v| per component (before
    server 12); "polar": length U(0, rand*|v|), direction U(-pi, pi) (MPObject::noise since 12)."""
    min_dash_power: float = -100.0
    """Lowest dash power (v9 -100: backward dashes; server 17+ 0: negative dashes do nothing)."""
    max_dash_power: float = 100.0
    """Highest dash power."""
    inertia_moment: float = 5.0
    """Turn inertia: actual turn = moment / (1 + inertia_moment * |v|)."""
    min_power: float = -100.0
    """Lowest kick power."""
    max_power: float = 100.0
    """Highest kick power."""
    min_moment: float = -180.0
    """Lowest turn moment (degrees)."""
    max_moment: float = 180.0
    """Highest turn moment (degrees)."""
    effort: float = 1.0
    """Dash effort (the server's effort_init = the default player type's effort_max); with
    ``stamina`` off every dash has this effort."""
    collisions: bool = True
    """Separate overlapping objects and damp their velocities by -0.1, as the server does."""
    stamina: bool = False
    """Model the server's stamina (stamina.py; rcssserver src/player.cpp Player::dash,
    updateStamina, recoverAll): a dash costs its power (a backward one twice), limited to
    stamina + extra_stamina; its acceleration is scaled by the player's effort, which falls
    while stamina is at or below effort_dec_thr * stamina_max and recovers above
    effort_inc_thr; every cycle stamina regains recovery * stamina_inc_max (within the
    capacity); the keepaway referee restores everything at a reset. Off by default: the
    Keepaway start script runs the server with stamina_inc_max 3500, which no dash exceeds."""
    stamina_max: float = 4000.0
    """Stamina at a reset and its ceiling (v9 4000; server 13+ 8000)."""
    stamina_inc_max: float = 45.0
    """Stamina regained per cycle at recovery 1 (server default 45; Keepaway's script 3500)."""
    extra_stamina: float = 0.0
    """Power a dash may use beyond the stamina left (v9 0; server 13+ 50)."""
    stamina_capacity: float = -1.0
    """Total stamina a player may regain (server 13+ 130600, restored at a reset); negative:
    no limit (v9)."""
    recover_dec_thr: float = 0.3
    """Recovery falls while stamina <= recover_dec_thr * stamina_max."""
    recover_dec: float = 0.002
    """Recovery lost per such cycle."""
    recover_min: float = 0.5
    """Lowest recovery."""
    effort_dec_thr: float = 0.3
    """Effort falls while stamina <= effort_dec_thr * stamina_max."""
    effort_dec: float = 0.005
    """Effort lost per such cycle."""
    effort_min: float = 0.6
    """Lowest effort (the default player type's effort_min)."""
    effort_inc_thr: float = 0.6
    """Effort rises while stamina >= effort_inc_thr * stamina_max."""
    effort_inc: float = 0.01
    """Effort gained per such cycle, up to ``effort``."""

    def __post_init__(self) -> None:
        for name, choices in _CHOICES.items():
            if getattr(self, name) not in choices:
                raise ValueError(f"ServerParams.{name} must be one of {sorted(choices)}, got "
                                 f"{getattr(self, name)!r}")
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("min_power", "min_moment", "min_dash_power", "collisions",
                          "stamina") or f.name in _CHOICES:
                continue
            if f.name == "stamina_capacity":
                if not (isinstance(value, (int, float)) and math.isfinite(value)):
                    raise ValueError(f"ServerParams.stamina_capacity must be a finite number "
                                     f"(negative: no limit), got {value!r}")
                continue
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"ServerParams.{f.name} must be a finite number >= 0, got "
                                 f"{value!r}")
        if not (isinstance(self.min_dash_power, (int, float))
                and math.isfinite(self.min_dash_power)
                and self.min_dash_power <= self.max_dash_power):
            raise ValueError(f"ServerParams.min_dash_power must be a finite number <= "
                             f"max_dash_power, got {self.min_dash_power!r}")
        for name in ("ball_decay", "player_decay"):
            if getattr(self, name) > 1.0:
                raise ValueError(f"ServerParams.{name} must be in [0, 1], got "
                                 f"{getattr(self, name)!r}")

    @property
    def kickable_distance(self) -> float:
        """Centre distance within which a player can kick: 0.3 + 0.085 + 0.7 = 1.085 m."""
        return self.player_size + self.ball_size + self.kickable_margin


@dataclass(frozen=True)
class KeepawayParams:
    """Keepaway framework constants: referee, reset placement and the fixed skills."""

    take_cycles: int = 4
    """A taker holding the ball kickable this many consecutive cycles ends the episode."""
    hold_taker_dist: float = 5.0
    """HoldBall shields the ball from the closest taker when it is within this distance (m)."""
    hold_angle_deg: float = 45.0
    """Shielding spot: this far off the line from the taker through the holder (degrees)."""
    hold_kick_ratio: float = 0.7
    """Keepers' hold spot: gap from the body edge as a fraction of kickable_margin (holdBall())."""
    taker_hold_kick_ratio: float = 0.3
    """Takers' hold spot ratio (the UT takers call holdBall(0.3))."""
    hold_still_dist: float = 0.3
    """A holder whose ball lies this close to its spot and stays kickable does not kick (m)."""
    pass_end_speed: float = 1.2
    """Ball speed wanted on arrival at the pass receiver (m/cycle)."""
    getopen_grid: int = 5
    """GetOpen candidate grid is getopen_grid x getopen_grid points."""
    getopen_border: float = 0.15
    """Grid inset from the region edge as a fraction of the region size."""
    getopen_lane: float = 0.3
    """Pass-lane cone: a taker at distance s along the lane blocks it within 0.3*s of the line."""
    getopen_stay: float = 1.5
    """A keeper within this distance of its GetOpen target does not move (m)."""
    mark_dist: float = 4.0
    """Takers beyond the interceptors mark the most open keeper at this distance (m)."""
    n_interceptors: int = 2
    """Takers closest to the ball that go for it."""
    reset_corner_spread: float = 3.0
    """Players start uniformly 0..this far inside their corner, per axis (m)."""
    reset_centre_spread: float = 1.0
    """Keepers beyond the third start uniformly within +-this of the centre, per axis (m)."""
    reset_ball_inset: float = 4.0
    """The ball starts this far in from the first keeper corner, per axis (m)."""
    server_referee: bool = True
    """The server's KeepawayRef (rcssserver src/referee.cpp): a taker within kickable distance
    counts a take cycle even with a keeper there, a keeper alone resets the count, nobody leaves
    it; the turnover is declared at the next cycle's check, after the ball-out check; the reset
    rotates the corner assignment over all keepers. False: the earlier simplified rule (any
    cycle without a taker resets, turnover declared at once, rotation over three corners)."""
    reset_keeps_body: bool = False
    """The reset moves the players without turning them, as the server does: KeepawayRef::
    resetField places each player with Player::place(pos) (rcssserver src/referee.cpp,
    src/player.cpp), which sets the position and zeroes the velocity and acceleration but
    leaves the body angle as the last episode left it. False: every player starts facing the
    ball. The game's first episode faces the ball either way (before it the UT players only
    connect and move; not modelled). Off by default (docs/benchmarks.md, "The reset as the
    server and the UT players do it")."""
    # Skills as the UT Keepaway players do them (tjpalmer/keepaway player/BasicPlayer.cc,
    # WorldModelPredict.cc, KeepawayPlayer.cc); each switch False restores the simplified skill.
    ut_pass: bool = True
    """PassBall by BasicPlayer::kickTo: speed from the ball's geometric decay, a repositioning
    kick (kickBallCloseToBody) or freeze when one kick cannot reach it. False: one capped kick."""
    ut_hold: bool = True
    """HoldBall as BasicPlayer::holdBall (stay-still check, turn to the opponent goal, else
    kickBallCloseToBody). False: the simplified hold (freeze when unreachable, face the centre)."""
    ut_move: bool = True
    """Moves as BasicPlayer::moveToPos / directTowards / dashToPoint (turn when the body is more
    than when_to_turn_deg off, WorldModel::getPowerForDash, negative dashes to stop or go back)
    and GetOpen's pass-lane cone as WorldModel::getNrInSetInCone. False: the simplified mover."""
    ut_intercept: bool = True
    """Interception and "who is fastest" by the UT iterative prediction
    (WorldModel::predictCommandToInterceptBall, predictNrCyclesToPoint: turns and dashes
    simulated). False: steady dash speed from the first cycle plus one turn."""
    ut_follow_through: bool = True
    """A passer repeats its pass only while the ball stays kickable on consecutive cycles
    (KeepawayPlayer::keeperWithBall); the pass goes to the k-th closest teammate again.
    False: the passer follows through until another player can kick."""
    ut_takers: bool = True
    """Takers as KeepawayPlayer::taker: markers mark the keeper with the fewest takers in the
    pass-lane cone from the fastest keeper (BasicPlayer::markMostOpenOpponent); no run at a
    held ball. False: mark the keeper farthest from any taker; run at a ball a keeper holds."""
    ut_intercept_close: bool = True
    """Within 3 cycles of the ball, intercept by BasicPlayer::interceptClose (intercept(false)
    passes it to predictCommandToInterceptBall, which takes it below 3 cycles): one dash to the
    body line's meeting point with a circle of player + ball + margin/6 around the ball's next
    position, at once with an opponent within 3 m; else turns, a collision or a stop that keep
    the ball within reach. False: predictCommandToInterceptBall's move only."""
    taker_rush_held_ball: bool = True
    """Not UT: a taker runs at a ball a keeper controls (moveToPos tolerating 30 degrees)
    instead of intercepting it. KeepawayPlayer::taker intercepts (intercept(false)) whatever a
    keeper does; that is False, and it is not the default because it can freeze a game under
    server19: a taker that needs more than one turn to a ball within 2.5 m turns its back to it
    (predictCommandTurnTowards, "turn around and intercept with back") and then sends dash -100
    (interceptClose, "do dash 1x, opponent close"; getPowerForDash clips to the server_param
    "minpower", the kick range, -100), which server 19 clips to nothing (min_dash_power 0);
    with a still ball held beside a keeper nothing changes again. The UT code has no branch
    that leaves this state either, and a frozen episode never reaches the server's keepaway
    log (KeepawayRef::logEpisode writes an episode when it ends), so the real server's episode
    table cannot rule it out (docs/benchmarks.md, "The UT takers at a held ball"). With
    wm_localisation the frozen games of seeds 0 and 2 play on, but an episode can still last
    minutes."""
    wm_collision: bool = True
    """World models (perception "server"/"exact") detect the agent's own collisions as the UT
    players do (WorldModel::updateAgentAndBallAfterSense): when sense_body's speed is (near) zero
    or reversed and much smaller than the speed its command predicted, with the ball close, the
    agent collided; if the ball is closer than any other player, the believed ball is put 0.2 m
    from the agent and its velocity multiplied by -0.1 (as the server does on a collision), and
    the agent's own position is the command's prediction. False: the collision goes unnoticed
    until the next see (the ball believed still rolling at pass speed through the receiver)."""
    wm_localisation: bool = False
    """World models (perception "server") place the agent itself as the UT players do
    (WorldModel::calculateStateAgent): a particle filter of 100 positions over the 55 flags'
    quantised distances (quantize_step_l) and directions, moved by the sensed velocity,
    re-drawn around the closest flag when no particle fits, resampled at random (drand48, each
    player's own stream seeded from the game's seed) every see; the position is the particles'
    mean and the neck angle the flags' mean direction from it, so the belief jitters by
    centimetres from see to see even when nothing moves. False: the true position at each see
    and the true neck angle to a degree. No effect under "exact" (nothing quantised to
    localise from) or "full". Off by default: it moved no calibration mean beyond its
    200-episode interval and costs about 8x the per-cycle time under "server" (docs/
    benchmarks.md, "The UT localisation from the flags")."""
    ut_int_commands: bool = False
    """The UT players send every command argument as a whole number, truncated towards zero
    (tjpalmer/keepaway player/SoccerTypes.cc, SoccerCommand::makeDashCommand "(dash %d)",
    makeTurnCommand "(turn %d)", makeKickCommand "(kick %d %d)", each a (int) cast), and the
    server executes those: a holder's turn of 0.7 degrees to the goal is (turn 0), a dash of
    -99.6 is (dash -99). The agent's own prediction keeps the unrounded turn and dash
    (updateAgentAndBallAfterSense: predictStateAfterCommand of the queued SoccerCommand) but
    predicts its kick from the truncated power and angle (predictBallInfoAfterCommand's
    (int) casts). False: the physics executes the skills' unrounded arguments. Off by default
    (docs/benchmarks.md, "The UT takers at a held ball")."""
    ut_fastest_with_takers: bool = False
    """A keeper without the ball decides who of the keepers goes for it as the UT players do
    (WorldModel::createInterceptFeatures, tjpalmer/keepaway player/WorldModelHighLevel.cc): the
    ball's predicted positions are checked for every player, takers too, and when a taker
    reaches the ball before any keeper, the fastest keeper is the one that reaches the point
    where that taker gets it soonest (getFastestInSetTo(OBJECT_SET_TEAMMATES, posObj, 0, 0)).
    False: the takers are not counted (the first keeper to reach the rolling ball goes).
    Off by default (docs/benchmarks.md, "The hand-coded keepers' decision path")."""
    ut_say_hear: bool = False
    """World models (perception "server"/"exact") take the UT players' say / hear messages
    (tjpalmer/keepaway KeepawayPlayer::makeSayMessage, WorldModelSayMsgTypes.cc WMBallInfo;
    rcssserver audio.cpp; sources in hear.py): every player says its ball belief each cycle, a
    kicker its own prediction of a kick that sends the ball away, a holder the ball with zero
    velocity, in the UT one-character encoding (1.45 / 0.93 m, 0.074 m/cycle steps); each hears
    one teammate's message at random in the next cycle and takes its ball if its own change
    information is older than 3 cycles (or than the message, with a velocity more than 0.3
    off) and the ball is beyond 3 m. OppPos and OurPos are not modelled (hear.py says why).
    False: no messages. Off by default (docs/benchmarks.md, "The UT players' say / hear
    messages")."""
    ut_reset_episode: bool = False
    """World models (perception "server"/"exact") forget the game at every reset as the UT
    players do: the referee's "training" message at an episode's end (rcssserver KeepawayRef::
    analyse, sendRefereeAudio) makes SenseHandler::analyzeHearMessage call
    WorldModel::resetEpisode (tjpalmer/keepaway player/), which sets the ball's and every
    player's time last seen to -1, so their confidence is 0 (Object::getConfidence) until the
    next see. A player whose ball confidence is below ball_conf_thr 0.90 then neither decides
    nor moves but searches the ball (KeepawayPlayer::keeper / taker -> BasicPlayer::searchBall:
    turnBodyToPoint 60 degrees towards the side where its stale ball belief lies); with a see in
    2 of 3 cycles that is about a third of the players in an episode's first cycle. False: the
    world models keep their confidence over a reset. Off by default (docs/benchmarks.md, "The
    reset as the server and the UT players do it")."""
    when_to_turn_deg: float = 7.0
    """PlayerSettings player_when_to_turn: body error above which a mover turns (degrees)."""
    when_to_kick: float = 0.85
    """PlayerSettings player_when_to_kick: kickTo shoots an out-of-reach pass anyway when the ball
    gains this share of ball_accel_max; it freezes the ball when the kick rate exceeds this share
    of kick_power_rate; else it repositions the ball."""
    when_to_intercept: int = 30
    """PlayerSettings player_when_to_intercept: cycles looked ahead when intercepting."""
    perception: str = "full"
    """What the players act on (perception.py): "server" = world models built from the
    server's quantised see (2 of 3 cycles) and sense_body messages, as the UT players do;
    "exact" = the same timing and prediction without quantisation; "full" = the true state
    every cycle (noise-free full-state mode). Still "full" by default: under server19 neither
    meets issue 11's calibration on every row; "server" (with wm_collision) meets random and
    always-hold and every ball-out share but leaves hand-coded 32 % short of the real server's
    12.6 s, "full" meets random only and leaves hand-coded 18 % short (docs/benchmarks.md,
    Fidelity); "server" is also slower per cycle."""

    def __post_init__(self) -> None:
        if self.perception not in L.PERCEPTION_MODES:
            raise ValueError(f"KeepawayParams.perception must be one of "
                             f"{', '.join(L.PERCEPTION_MODES)}, got {self.perception!r}")
        for f in fields(self):
            if f.name == "perception":
                continue
            value = getattr(self, f.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"KeepawayParams.{f.name} must be a finite number >= 0, got "
                                 f"{value!r}")
        if self.take_cycles < 1 or self.getopen_grid < 1:
            raise ValueError("KeepawayParams.take_cycles and getopen_grid must be >= 1")
        if self.getopen_border >= 0.5:
            raise ValueError(f"KeepawayParams.getopen_border must be < 0.5, got "
                             f"{self.getopen_border!r}")


UT_SKILL_SWITCHES = ("ut_pass", "ut_hold", "ut_move", "ut_intercept", "ut_intercept_close",
                     "ut_follow_through", "ut_takers")
"""KeepawayParams switches of the UT skills (issue 11 item 5), for ablations."""


def simple_skills(keepaway: KeepawayParams | None = None) -> KeepawayParams:
    """``keepaway`` (default KeepawayParams()) with every UT skill switch off."""
    return replace(keepaway or KeepawayParams(), **{f: False for f in UT_SKILL_SWITCHES})


def pack_params(task: TaskConfig, server: ServerParams | None = None,
                keepaway: KeepawayParams | None = None, noise: bool = True) -> np.ndarray:
    """Flatten the constants into the kernels' float64 vector (layout.py); noise=False: rand 0.

    ``server`` None: the task's physics preset (task.physics).
    """
    server = server if server is not None else physics_preset(task.physics)
    keepaway = keepaway or KeepawayParams()
    if not isinstance(server, ServerParams):
        raise TypeError(f"params must be a ServerParams, got {type(server).__name__}")
    if not isinstance(keepaway, KeepawayParams):
        raise TypeError(f"behaviour must be a KeepawayParams, got {type(keepaway).__name__}")
    pr = np.zeros(L.N_PARAMS, dtype=np.float64)
    s = asdict(server)
    for name in s:
        value = _CHOICES[name][s[name]] if name in _CHOICES else s[name]
        pr[getattr(L, name.upper())] = float(value)
    k = asdict(keepaway)
    k["perception"] = L.PERCEPTION_MODES[k["perception"]]
    for name in k:
        pr[getattr(L, name.upper())] = float(k[name])
    if not noise:
        pr[L.BALL_RAND] = 0.0
        pr[L.PLAYER_RAND] = 0.0
        pr[L.KICK_RAND] = 0.0
    pr[L.KICKABLE_DIST] = server.kickable_distance
    pr[L.HALF_REGION] = task.region_size_m / 2.0
    pr[L.SEE_NOISE_OFF] = L.cycle_noise_size(task.n_keepers, task.n_takers)
    pr[L.RESET_SEE_NOISE_OFF] = L.reset_noise_size(task.n_keepers, task.n_takers)
    return pr


PHYSICS_PRESETS: dict[str, ServerParams] = {
    "v9": ServerParams(),
    "server19": ServerParams(ball_speed_max=3.0, player_speed_max=1.05, kick_rand=0.1,
                             kick_noise="v12", movement_noise="polar", min_dash_power=0.0,
                             stamina_max=8000.0, extra_stamina=50.0, stamina_capacity=130600.0),
}
"""Physics presets by name (module docstring): the paper's era (v9, default) and server 19."""

DEFAULT_PHYSICS = "v9"


def check_physics_name(name: str) -> str:
    """``name`` if it is a preset, else ValueError listing the valid names."""
    if not isinstance(name, str) or name not in PHYSICS_PRESETS:
        raise ValueError(f"unknown physics preset {name!r}; valid: "
                         f"{', '.join(sorted(PHYSICS_PRESETS))}")
    return name


def physics_preset(name: str) -> ServerParams:
    """The ServerParams of a named preset ("v9", "server19"); ValueError for other names."""
    return PHYSICS_PRESETS[check_physics_name(name)]
