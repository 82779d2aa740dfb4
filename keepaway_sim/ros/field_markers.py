"""The field as a visualization_msgs/MarkerArray: region outline, keepers, takers and ball.

Built once; `update` only moves the existing points, so publishing it allocates no new markers.
"""

from __future__ import annotations

from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

FRAME = "keepaway_field"


def _marker(ident: int, ns: str, kind: int, size: float, rgb: tuple[float, float, float]):
    m = Marker(id=ident, ns=ns, type=kind, action=Marker.ADD)
    m.header.frame_id = FRAME
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = m.scale.z = size
    m.color = ColorRGBA(r=rgb[0], g=rgb[1], b=rgb[2], a=1.0)
    return m


class FieldMarkers:
    """One MarkerArray per task; `update(positions, stamp)` refreshes it from the world arrays."""

    def __init__(self, n_keepers: int, n_takers: int, region_size_m: float):
        self.n, self.m = n_keepers, n_takers
        half = region_size_m / 2.0
        region = _marker(0, "region", Marker.LINE_STRIP, 0.1, (1.0, 1.0, 1.0))
        region.points = [Point(x=x * half, y=y * half)
                         for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1))]
        keepers = _marker(1, "keepers", Marker.SPHERE_LIST, 0.6, (0.1, 0.4, 1.0))
        keepers.points = [Point() for _ in range(n_keepers)]
        takers = _marker(2, "takers", Marker.SPHERE_LIST, 0.6, (1.0, 0.2, 0.1))
        takers.points = [Point() for _ in range(n_takers)]
        ball = _marker(3, "ball", Marker.SPHERE, 0.3, (1.0, 1.0, 0.2))
        self.msg = MarkerArray(markers=[region, keepers, takers, ball])
        self._moving = (keepers.points, takers.points)

    def update(self, positions, stamp) -> MarkerArray:
        """positions: (n + m + 1, 2) array of keepers, takers, ball (metres)."""
        keepers, takers = self._moving
        for i, p in enumerate(keepers):
            p.x, p.y = float(positions[i, 0]), float(positions[i, 1])
        for j, p in enumerate(takers):
            row = positions[self.n + j]
            p.x, p.y = float(row[0]), float(row[1])
        ball = self.msg.markers[3].pose.position
        row = positions[self.n + self.m]
        ball.x, ball.y = float(row[0]), float(row[1])
        for marker in self.msg.markers:
            marker.header.stamp = stamp
        return self.msg
