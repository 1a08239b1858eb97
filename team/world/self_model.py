"""The player itself: pose by localisation plus dead reckoning, velocity, tracked neck, stamina, type.

sense_body reports the velocity already decayed, so the step's displacement is v / decay; its speed DIR and
head_angle are truncated, so the neck is tracked from the commands we sent and only resynchronised when the
report contradicts it.
"""

from __future__ import annotations

import math

from team.body import DEFAULT_BODY, BodyParams, bipedal_turn, turn_actual
from team.geometry import DEG, normalize_angle
from team.world.localization import Pose

VIEW_ANGLES = {"narrow": 60.0, "normal": 120.0, "wide": 180.0}  # synch-see (v18+) cone widths


def untruncate(v: float) -> float:
    """Best estimate of a value the server truncated toward zero to an integer (midpoint of the interval)."""
    return v + 0.5 if v > 0 else v - 0.5 if v < 0 else 0.0


class SelfModel:
    """Own state in our frame (angles in degrees, body absolute in our frame, neck relative to the body)."""

    __slots__ = (
        "body",
        "capacity",
        "collision",
        "counts",
        "effort",
        "frozen",
        "goalie",
        "moved_at",
        "neck",
        "params",
        "pending",
        "pos_var",
        "recovery",
        "stamina",
        "stamina_capacity",
        "type_id",
        "view_quality",
        "view_width",
        "vx",
        "vy",
        "x",
        "y",
    )

    def __init__(self, params: BodyParams = DEFAULT_BODY, stamina_capacity: float = 130600.0) -> None:
        self.x = self.y = 0.0
        self.vx = self.vy = 0.0
        self.body = 0.0
        self.neck = 0.0
        self.pos_var = 1e4  # unknown until the first see / move
        self.stamina = params.stamina_max
        self.effort = params.effort_max
        self.recovery = 1.0
        self.capacity = stamina_capacity
        self.stamina_capacity = stamina_capacity
        self.view_width = "normal"
        self.view_quality = "high"
        self.params = params
        self.type_id = 0
        self.goalie = False
        self.counts: tuple[int, int, int, int] | None = None  # turn, turn_neck, move, dash
        self.pending: dict[str, tuple[float, ...]] = {}
        self.moved_at = -1
        self.collision = False
        self.frozen = 0  # cycles the body stays frozen after a tackle or a charged foul (sense_body)

    @property
    def head(self) -> float:
        """Direction of the head (body + neck) in our frame."""
        return normalize_angle(self.body + self.neck)

    @property
    def view_angle(self) -> float:
        """Full width (deg) of the current view cone."""
        return VIEW_ANGLES.get(self.view_width, 120.0)

    @property
    def pos_err(self) -> float:
        """Standard deviation estimate of the own position (m)."""
        return math.sqrt(self.pos_var)

    def apply_sense_body(self, sb, cycle: int) -> None:
        """Dead reckoning and body state from one team.messages.SenseBody."""
        p = self.params
        prev_speed = math.hypot(self.vx, self.vy)
        counts = (sb.turn_count, sb.turn_neck_count, sb.move_count, sb.dash_count)
        self.frozen = max(sb.tackle_expires, sb.foul_charged)
        old = self.counts
        self.counts = counts
        pend = self.pending
        turned = necked = moved = dashed = False
        if old is not None:
            turned = counts[0] > old[0]
            necked = counts[1] > old[1]
            moved = counts[2] > old[2]
            dashed = counts[3] > old[3]
        if turned and "turn" in pend:
            self.body = normalize_angle(self.body + turn_actual(pend.pop("turn")[0], prev_speed,
                                                                p.inertia_moment, p.max_moment))
        if necked and "turn_neck" in pend:
            self.neck = min(90.0, max(-90.0, self.neck + pend.pop("turn_neck")[0]))
        # Resynchronise the neck when the truncated report contradicts the tracked value.
        rep = float(sb.head_angle)
        tol = 0.501 if rep != 0.0 else 1.001
        if abs(self.neck - untruncate(rep)) > tol:
            self.neck = untruncate(rep)
        if moved and "move" in pend:
            self.x, self.y = pend.pop("move")[:2]
            self.pos_var = 0.0025
            self.moved_at = cycle
        # Velocity, relative to the head, direction truncated.
        amount = sb.speed_amount
        if amount > 0.0:
            a = (self.body + self.neck + untruncate(sb.speed_dir)) * DEG
            self.vx, self.vy = amount * math.cos(a), amount * math.sin(a)
        else:
            self.vx = self.vy = 0.0
        self.collision = bool(sb.collision)
        if not moved:
            k = 1.0 / p.player_decay
            self.x += self.vx * k
            self.y += self.vy * k
            self.pos_var += (0.1 * amount * k) ** 2 + (0.006 * k) ** 2 + (0.04 if self.collision else 0.0)
        # Stamina: the server reports stamina, effort, capacity; recovery is estimated.
        cost = pend.pop("dash")[0] if dashed and "dash" in pend else 0.0
        legs = pend.pop("legs", None)
        if dashed and legs is not None and legs[0] > 0.0:
            self.body = normalize_angle(self.body + bipedal_turn(*legs, self.effort, p))
        if old is not None and self.stamina - cost <= p.stamina_threshold:
            self.recovery = max(0.5, self.recovery - 0.002)
        self.stamina = sb.stamina
        self.effort = sb.effort
        if sb.capacity is not None:
            if sb.capacity >= self.stamina_capacity and sb.stamina >= p.stamina_max:
                self.recovery = 1.0  # kick-off refill of a new half
            self.capacity = sb.capacity
        self.view_width = sb.view_width
        self.view_quality = sb.view_quality

    def apply_pose(self, pose: Pose, head_known: bool) -> None:
        """Merge a localisation result: fuse with dead reckoning when consistent, else take it."""
        vvar = max(pose.pos_err * pose.pos_err, 0.0025)
        if pose.n_flags >= 2 or head_known:
            rot = normalize_angle(pose.head - (self.body + self.neck)) * DEG
            if rot:
                c, s = math.cos(rot), math.sin(rot)
                self.vx, self.vy = self.vx * c - self.vy * s, self.vx * s + self.vy * c
            self.body = normalize_angle(pose.head - self.neck)
        dvar = self.pos_var
        d2 = (pose.x - self.x) ** 2 + (pose.y - self.y) ** 2
        if d2 <= 9.0 * (dvar + vvar) and dvar < 1.0:
            w = dvar / (dvar + vvar)
            self.x += w * (pose.x - self.x)
            self.y += w * (pose.y - self.y)
            self.pos_var = dvar * vvar / (dvar + vvar)
        else:
            self.x, self.y, self.pos_var = pose.x, pose.y, vvar
