"""Synthetic game logs for tests and tools: script shows frame by frame, write ULG4/5/6 text or JSON.

Touch events are set explicitly (``kicks=[slot]`` sets the kick flag and bumps the kick count), so a
test knows the true event counts by construction.
"""

from __future__ import annotations

import copy
import gzip
import json
from dataclasses import dataclass, field
from pathlib import Path

from team.replay.rcg import (
    COUNT_NAMES,
    N_SLOTS,
    STATE_CATCH,
    STATE_GOALIE,
    STATE_KICK,
    STATE_STAND,
    STATE_TACKLE,
    slot_player,
)

_STOP_MODES = ("goal_", "foul_charge_", "offside_", "back_pass_", "free_kick_fault_", "catch_fault_",
               "illegal_defense_")


@dataclass
class SynthPlayer:
    """Mutable state of one synthetic player slot."""

    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    body: float = 0.0
    neck: float = 0.0
    type: int = 0
    state: int = STATE_STAND
    stamina: float = 8000.0
    effort: float = 1.0
    recovery: float = 1.0
    capacity: float = 130600.0
    counts: list[int] = field(default_factory=lambda: [0] * len(COUNT_NAMES))


@dataclass
class SynthFrame:
    """One recorded show (deep copies of the player states)."""

    time: int
    playmode: str
    score: tuple[int, int]
    ball: tuple[float, float, float, float]
    players: list[SynthPlayer]


class SynthLog:
    """Build a log show by show. Slots follow :func:`team.replay.rcg.slot_index` (l1..l11, r1..r11)."""

    def __init__(self, team_l: str = "Left", team_r: str = "Right") -> None:
        self.team_l = team_l
        self.team_r = team_r
        self.players = []
        for i in range(N_SLOTS):
            side, unum = slot_player(i)
            sign = -1.0 if side == "l" else 1.0
            p = SynthPlayer(sign * (4.0 * unum), -20.0 + 3.0 * unum)
            if unum == 1:
                p.state |= STATE_GOALIE
            self.players.append(p)
        self.frames: list[SynthFrame] = []
        self.ball = (0.0, 0.0, 0.0, 0.0)
        self.playmode = "before_kick_off"
        self.score = (0, 0)
        self.time = 0

    def show(
        self,
        time: int | None = None,
        playmode: str | None = None,
        ball: tuple[float, float, float, float] | None = None,
        kicks: tuple[int, ...] | list[int] = (),
        tackles: tuple[int, ...] | list[int] = (),
        catches: tuple[int, ...] | list[int] = (),
        moves: dict[int, tuple[float, float]] | None = None,
        teleports: tuple[int, ...] | list[int] = (),
        score: tuple[int, int] | None = None,
        stamina: dict[int, float] | None = None,
    ) -> SynthFrame:
        """Record one show. ``time`` defaults to the previous time + 1 (or the same in a stoppage mode).

        ``moves`` sets positions (running); ``teleports`` are slots whose move lands via ``(move)``
        (the move count is bumped). Flags are set for this show only, as the server does.
        """
        if playmode is not None:
            self.playmode = playmode
        if time is None:
            stopped = self.frames and self.playmode.startswith(_STOP_MODES) and \
                self.frames[-1].playmode == self.playmode
            time = self.time if stopped else self.time + 1
        self.time = time
        if ball is not None:
            self.ball = ball
        if score is not None:
            self.score = score
        for p in self.players:
            p.state &= STATE_STAND | STATE_GOALIE
        for i, (x, y) in (moves or {}).items():
            self.players[i].x, self.players[i].y = x, y
        for i in teleports:
            self.players[i].counts[COUNT_NAMES.index("move")] += 1
        for i in kicks:
            self.players[i].state |= STATE_KICK
            self.players[i].counts[COUNT_NAMES.index("kick")] += 1
        for i in tackles:
            self.players[i].state |= STATE_TACKLE
            self.players[i].counts[COUNT_NAMES.index("tackle")] += 1
        for i in catches:
            self.players[i].state |= STATE_CATCH
            self.players[i].counts[COUNT_NAMES.index("catch")] += 1
        for i, v in (stamina or {}).items():
            self.players[i].stamina = v
        frame = SynthFrame(time, self.playmode, self.score, self.ball, copy.deepcopy(self.players))
        self.frames.append(frame)
        return frame

    # ------------------------------------------------------------------------------------- writing

    def text(self, version: int = 6) -> str:
        """The log as ULG4/5/6 text (header lines with a few parameters, then playmode/team/show)."""
        out = [f"ULG{version}",
               "(server_param (ball_decay 0.94)(goal_width 14.02)(stamina_max 8000)(effort_dec_thr 0.3)"
               '(landmark_file "~/x.xml"))',
               "(player_param (player_types 18)(pt_max 1))",
               "(player_type (id 0)(player_speed_max 1.05)(kickable_margin 0.7))"]
        mode = None
        score = None
        for f in self.frames:
            if f.playmode != mode:
                out.append(f"(playmode {f.time} {f.playmode})")
                mode = f.playmode
            if f.score != score:
                out.append(f"(team {f.time} {self.team_l} {self.team_r} {f.score[0]} {f.score[1]})")
                score = f.score
            out.append(self._show_text(f, version))
        out.append(f'(msg {self.time} 1 "(result 0 {self.team_l}_{self.score[0]}-vs-'
                   f'{self.team_r}_{self.score[1]})")')
        return "\n".join(out) + "\n"

    @staticmethod
    def _show_text(f: SynthFrame, version: int) -> str:
        b = f.ball
        parts = [f"(show {f.time} ((b) {b[0]:g} {b[1]:g} {b[2]:g} {b[3]:g})"]
        for i, p in enumerate(f.players):
            side, unum = slot_player(i)
            state = hex(p.state) if p.state else "0"
            s = (f"(({side} {unum}) {p.type} {state} {p.x:g} {p.y:g} {p.vx:g} {p.vy:g} {p.body:g} {p.neck:g}"
                 f" (v h 90)")
            if version >= 6:
                s += " (fp 0 0)"
            s += f" (s {p.stamina:g} {p.effort:g} {p.recovery:g}"
            s += f" {p.capacity:g})" if version >= 5 else ")"
            counts = p.counts if version >= 6 else p.counts[:11]
            s += " (c " + " ".join(str(c) for c in counts) + "))"
            parts.append(s)
        return " ".join(parts) + ")"

    def json_text(self) -> str:
        """The log as a JSON game log (game_log_version -1), one record a line like the server."""
        recs: list[dict] = [{"version": "19.0.0"}, {"timestamp": "2026-01-01T00:00:00+0000"},
                            {"server_param": {"ball_decay": 0.94, "goal_width": 14.02, "stamina_max": 8000,
                                              "effort_dec_thr": 0.3}},
                            {"player_param": {"player_types": 18}},
                            {"player_type": {"id": 0, "player_speed_max": 1.05}}]
        mode = None
        score = None
        last_time = None
        stime = 0
        for f in self.frames:
            stime = stime + 1 if f.time == last_time else 0
            last_time = f.time
            tm: dict = {"time": f.time}
            if stime:
                tm["stime"] = stime
            if f.playmode != mode:
                recs.append({"playmode": {**tm, "mode": f.playmode}})
                mode = f.playmode
            if f.score != score:
                recs.append({"team": {**tm, "l": {"name": self.team_l, "score": f.score[0]},
                                      "r": {"name": self.team_r, "score": f.score[1]}}})
                score = f.score
            players = []
            for i, p in enumerate(f.players):
                side, unum = slot_player(i)
                d = {"side": side, "unum": unum, "type": p.type, "state": p.state, "x": p.x, "y": p.y,
                     "vx": p.vx, "vy": p.vy, "body": p.body, "neck": p.neck, "vq": "h", "vw": 90,
                     "stamina": p.stamina, "effort": p.effort, "recovery": p.recovery, "capacity": p.capacity}
                d.update(zip(COUNT_NAMES, p.counts, strict=True))
                players.append(d)
            b = f.ball
            recs.append({"show": {**tm, "ball": {"x": b[0], "y": b[1], "vx": b[2], "vy": b[3]},
                                  "players": players}})
        return "[\n" + ",\n".join(json.dumps(r, separators=(",", ":")) for r in recs) + "\n]\n"

    def write(self, path: str | Path, version: int = 6, compress: bool = False) -> Path:
        """Write as ULG``version`` text (4, 5, 6) or JSON (-1); gzip when ``compress``."""
        p = Path(path)
        data = self.json_text() if version == -1 else self.text(version)
        if compress:
            with gzip.open(p, "wt", encoding="utf-8") as fh:
                fh.write(data)
        else:
            p.write_text(data, encoding="utf-8")
        return p
