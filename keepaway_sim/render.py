"""Render recorded episodes: an animated GIF (matplotlib frames saved by pillow) and a PNG strip.

A recording is a list of KeepawayGame.snapshot() dicts, one per cycle (see record_episode).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

KEEPER_COLOUR = "tab:blue"
TAKER_COLOUR = "tab:red"
BALL_COLOUR = "black"


def record_episode(game, policy: Callable[[np.ndarray], int] | None = None,
                   max_cycles: int = 600) -> list[dict]:
    """Play the game's current episode with ``policy`` (None: HoldBall); snapshots per cycle."""
    frames = [game.snapshot()]
    while not game.done and game.cycle < max_cycles:
        actions = {} if policy is None else {k: int(policy(game.state(k)))
                                             for k in game.deciding_keepers()}
        game.step(actions)
        frames.append(game.snapshot())
    return frames


def _draw(ax, snap: dict, title: bool = True) -> None:
    """Draw one snapshot on a matplotlib Axes: region, players with body direction, ball."""
    from matplotlib.patches import Rectangle

    half = snap["region_size_m"] / 2.0
    ax.clear()
    ax.add_patch(Rectangle((-half, -half), 2 * half, 2 * half, fill=False, lw=1.5,
                           color="0.3"))
    ax.set_xlim(-half - 1, half + 1)
    ax.set_ylim(-half - 1, half + 1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for key, body_key, colour in (("keepers", "keeper_body", KEEPER_COLOUR),
                                  ("takers", "taker_body", TAKER_COLOUR)):
        pts = snap[key]
        ax.scatter(pts[:, 0], pts[:, 1], s=60, c=colour, zorder=3)
        ends = pts + 0.9 * np.column_stack([np.cos(snap[body_key]), np.sin(snap[body_key])])
        for p, e in zip(pts, ends):
            ax.plot([p[0], e[0]], [p[1], e[1]], c=colour, lw=1)
        if key == "keepers":
            for i, p in enumerate(pts):
                ax.annotate(str(i), p, textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.scatter([snap["ball"][0]], [snap["ball"][1]], s=18, c=BALL_COLOUR, zorder=4)
    if title:
        end = f" {snap['end_reason']}" if snap["done"] else ""
        ax.set_title(f"ep {snap['episode']} t={snap['cycle'] / 10:.1f}s{end}", fontsize=8)


def save_gif(frames: Sequence[dict], path: str, fps: int = 10, size_in: float = 4.0) -> None:
    """Write an animated GIF of the snapshots (fps frames per second of wall time)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    fig, ax = plt.subplots(figsize=(size_in, size_in), dpi=80)
    images = []
    for snap in frames:
        _draw(ax, snap)
        fig.canvas.draw()
        rgba = np.asarray(fig.canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[:, :, :3].copy()))
    plt.close(fig)
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps),
                   loop=0)


def save_strip(frames: Sequence[dict], path: str, n_panels: int = 8, cols: int = 4) -> None:
    """Write a PNG grid of n_panels snapshots evenly spaced over the episode."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_panels = max(1, min(n_panels, len(frames)))
    idx = np.linspace(0, len(frames) - 1, n_panels).round().astype(int)
    cols = min(cols, n_panels)
    rows = int(np.ceil(n_panels / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.6 * rows), dpi=90, squeeze=False)
    for ax in axes.flat:
        ax.set_axis_off()
    for ax, i in zip(axes.flat, idx):
        ax.set_axis_on()
        _draw(ax, frames[i])
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def snapshot_image(snap: dict, size_in: float = 4.0) -> np.ndarray:
    """One snapshot as an (H, W, 3) uint8 RGB array."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(size_in, size_in), dpi=80)
    _draw(ax, snap)
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()
    plt.close(fig)
    return img
