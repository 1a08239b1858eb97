"""One player process: connect, then receive -> parse -> update the world -> decide -> send, every cycle.

Real-time mode: decide once per cycle right after ``sense_body`` (waiting a few ms for the ``see`` that
v18+ synch-see sends in the same millisecond when one is due). Synch mode: decide on ``(think)`` and
answer ``(done)``. The decision CPU time is measured per cycle and logged (mean/p99) at exit. Expected
failures (no server, team full, server gone) end the process with one line on stderr and status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import logging
import math
import sys
import time
from pathlib import Path
from typing import Any

from team.config import ConfigError, load_config
from team.process import setup_logging, stop_on_signals

log = logging.getLogger("team.player")
timing_log = logging.getLogger("team.player.timing")  # INFO even when the root level is WARNING
timing_log.setLevel(logging.INFO)

SEE_WAIT = 0.004  # seconds to wait after sense_body for a due see (same-millisecond in v18+ synch-see)
GAME_OVER_SILENCE = 1.0  # seconds of silence after time_over that end the player early
VIEW_PERIODS = {"narrow": 1, "normal": 2, "wide": 3}


class PlayerExit(Exception):
    """The player has to stop; ``str()`` is the one-line reason, ``status`` the exit status."""

    def __init__(self, reason: str, status: int = 2) -> None:
        super().__init__(reason)
        self.status = status


def _mean_p99(v: list[float]) -> tuple[float, float]:
    """(mean, 99th percentile) of ``v`` in milliseconds."""
    n = len(v)
    s = sorted(v)
    return 1000.0 * sum(v) / n, 1000.0 * s[min(n - 1, math.ceil(0.99 * n) - 1)]


class CycleTimer:
    """Per-cycle CPU times: the decision alone, and the whole cycle (parse + world update + decision)."""

    __slots__ = ("cpu", "cycle", "wall")

    def __init__(self) -> None:
        self.cpu: list[float] = []  # decision CPU (process_time) per cycle
        self.wall: list[float] = []  # decision wall time (perf_counter) per cycle
        self.cycle: list[float] = []  # process CPU between consecutive decisions (everything the player did)

    def add(self, cpu: float, wall: float, cycle: float | None = None) -> None:
        """Record one decision (seconds)."""
        self.cpu.append(cpu)
        self.wall.append(wall)
        if cycle is not None:
            self.cycle.append(cycle)

    def dump(self, path: str | Path) -> None:
        """Raw per-cycle times for benchmarks: float64 rows (decision cpu, decision wall, cycle cpu) in s."""
        import numpy as np

        n = len(self.cpu)
        rows = np.full((n, 3), np.nan)
        rows[:, 0] = self.cpu
        rows[:, 1] = self.wall
        cyc = self.cycle[-n:] if self.cycle else []
        if cyc:
            rows[n - len(cyc) :, 2] = cyc
        rows.tofile(str(path))

    def summary(self) -> str:
        """'decision timing: cycles=N cpu_mean_ms=.. cpu_p99_ms=.. wall_.. cycle_cpu_mean_ms=.. ..'."""
        n = len(self.cpu)
        if n == 0:
            return "decision timing: cycles=0"
        cm, cp = _mean_p99(self.cpu)
        wm, wp = _mean_p99(self.wall)
        text = (
            f"decision timing: cycles={n} cpu_mean_ms={cm:.4f} cpu_p99_ms={cp:.4f} "
            f"wall_mean_ms={wm:.4f} wall_p99_ms={wp:.4f}"
        )
        if self.cycle:
            ym, yp = _mean_p99(self.cycle)
            text += f" cycle_cpu_mean_ms={ym:.4f} cycle_cpu_p99_ms={yp:.4f}"
        return text


class PlayerLoop:
    """The I/O shell around world model + agent; ``conn`` needs ``send(*cmds)`` and ``recv(timeout)``.

    ``parse`` turns a raw datagram into a message record; the loop dispatches on the record type.
    Separated from the socket so tests can drive it with recorded messages.
    """

    def __init__(
        self,
        conn: Any,
        world: Any,
        agent: Any,
        parse: Any,
        *,
        synch: bool,
        server_timeout: float = 5.0,
        belief: Any = None,
    ) -> None:
        from team import messages as m

        self.conn = conn
        self.world = world
        self.agent = agent
        self.parse = parse
        self.synch = synch
        self.server_timeout = server_timeout
        self.belief = belief
        self.timer = CycleTimer()
        self.stopping = False
        self.decided_time: int | None = None  # sense_body time we already acted on (real-time mode)
        self.decided_stamp = -1  # number of sense_bodies at the last decision
        self.sense_count = 0
        self.last_see_time = -10
        self.view_period = 2
        self.errors = 0
        self._last_act_cpu = 0.0
        self._belief_time = -1
        self._stoppage = 0
        self.thinks = 0  # (think)s received since the last (done)
        self._m = m
        self.server_params: Any = None
        self._handlers = {
            m.SenseBody: self._on_sense_body,
            m.See: self._on_see,
            m.Hear: self._on_hear,
            m.Think: self._on_think,
            m.Error: self._on_error,
            m.Warning: self._on_warning,
            m.ServerParamMsg: self._on_server_param,
            m.PlayerTypeMsg: self._on_player_type,
        }

    # -- messages ------------------------------------------------------------------------------------

    def _on_sense_body(self, msg: Any) -> None:
        self.world.update_sense_body(msg)
        self.sense_count += 1
        self.view_period = VIEW_PERIODS.get(msg.view_width, 2)

    def _on_see(self, msg: Any) -> None:
        self.world.update_see(msg)
        self.last_see_time = msg.time

    def _on_hear(self, msg: Any) -> None:
        self.world.update_hear(msg)

    def _on_think(self, msg: Any) -> None:
        if not self.synch:
            log.warning("got (think): the server runs in synch mode; switching to synch decisions")
            self.synch = True
        self.thinks += 1

    def _synch_cycle(self) -> None:
        """After a (think): take in whatever else is queued (a backlog after a stall), then act once."""
        while True:
            text = self._recv(0.0)
            if text is None:
                break
            self.handle(text)
        if self.thinks > 1:
            log.info("%d (think)s were queued: answering once", self.thinks)
        self.thinks = 0
        self.act(done=True)

    def _on_error(self, msg: Any) -> None:
        self.errors += 1
        log.warning("server error: %s", msg.text)

    def _on_warning(self, msg: Any) -> None:
        log.info("server warning: %s", msg.text)

    def _on_server_param(self, msg: Any) -> None:
        from team.params import ServerParams

        sp = ServerParams.from_message(msg)
        self.server_params = sp
        self.world.set_params(server=sp)
        if bool(sp.synch_mode) != self.synch:
            log.warning("server runs in %s mode; following it", "synch" if sp.synch_mode else "real-time")
            self.synch = bool(sp.synch_mode)

    def _on_player_type(self, msg: Any) -> None:
        from team.params import PlayerType

        self.world.set_params(player_types={msg.id: PlayerType.from_message(msg, self.server_params)})

    def handle(self, text: str) -> type | None:
        """Parse and dispatch one datagram; returns the message type (None when unparsable)."""
        try:
            msg = self.parse(text)
        except ValueError as exc:  # ProtocolError is a ValueError
            log.warning("%s", exc)
            return None
        return self.dispatch(msg)

    def dispatch(self, msg: Any) -> type:
        """Feed one parsed message to the world model / the loop; returns its type."""
        handler = self._handlers.get(type(msg))
        if handler is not None:
            handler(msg)
        else:
            self.world.update(msg)
        return type(msg)

    # -- decisions -----------------------------------------------------------------------------------

    def act(self, done: bool = False) -> None:
        """Decide once and send the commands (+ ``(done)`` in synch mode) in one datagram."""
        c0 = time.process_time()
        w0 = time.perf_counter()
        cmds = self.agent.decide(self.world)
        c1 = time.process_time()
        self.timer.add(
            c1 - c0, time.perf_counter() - w0, c1 - self._last_act_cpu if self._last_act_cpu else None
        )
        self._last_act_cpu = c1
        if done:
            cmds = [*cmds, "(done)"]
        if cmds:
            self.conn.send(*cmds)
            self.world.note_commands(cmds)
        if self.belief is not None:
            self._write_belief()
        self.decided_stamp = self.sense_count

    def _write_belief(self) -> None:
        w = self.world
        t = w.time
        self._stoppage = self._stoppage + 1 if t == self._belief_time else 0
        self._belief_time = t
        ball = w.ball
        if ball.known:
            self.belief.write(t, w.x, w.y, w.body, ball.x, ball.y, w.ball_conf, stoppage=self._stoppage,
                              ball_vx=ball.vx, ball_vy=ball.vy)
        else:
            self.belief.write(t, w.x, w.y, w.body, stoppage=self._stoppage)

    def _see_due(self) -> bool:
        """True when a synch-see should arrive this cycle and has not yet (its period is 1-3 cycles)."""
        t = self.world_time()
        return t is not None and t - self.last_see_time >= self.view_period

    def world_time(self) -> int | None:
        """The cycle of the latest sense_body as the world model knows it."""
        return getattr(self.world, "time", None)

    def _recv(self, timeout: float) -> str | None:
        try:
            return self.conn.recv(timeout)
        except TimeoutError:
            return None

    def run(self) -> None:
        """Loop until the server goes silent, the process is told to stop, or the connection fails."""
        m = self._m
        last_msg = time.monotonic()
        while not self.stopping:
            text = self._recv(0.2)
            now = time.monotonic()
            if text is None:
                silent = now - last_msg
                if silent > self.server_timeout:
                    raise PlayerExit(f"server silent for {self.server_timeout:g} s: exiting", status=0)
                if silent > GAME_OVER_SILENCE and self.world.play_mode == "time_over":
                    raise PlayerExit("game over and the server went quiet: exiting", status=0)
                continue
            last_msg = now
            kind = self.handle(text)
            if kind is m.Think:
                self._synch_cycle()
            elif kind is m.SenseBody and not self.synch:
                self._realtime_cycle()

    def _realtime_cycle(self) -> None:
        """After a sense_body: drain what arrived in the same burst (hears, see), then decide once."""
        m = self._m
        deadline = time.perf_counter() + (SEE_WAIT if self._see_due() else 0.0)
        while True:
            wait = deadline - time.perf_counter()
            text = self._recv(wait if wait > 0 else 0.0)
            if text is None:
                break
            kind = self.handle(text)
            if kind is m.See:
                deadline = 0.0  # the see is in: drain the rest without waiting
            elif kind is m.Think:  # the server is in synch mode after all: answer the think
                self._synch_cycle()
                return
        if self.decided_stamp != self.sense_count:
            self.act()


# ------------------------------------------------------------------------------------------------
# process entry
# ------------------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """Command-line interface of ``python -m team.player``."""
    p = argparse.ArgumentParser(prog="python -m team.player", description="one Delaunay FC player")
    p.add_argument("--config", default=None, help="team config (default conf/team.yaml)")
    p.add_argument("--host", default=None, help="server host (default from the config)")
    p.add_argument("--port", type=int, default=None, help="server player port (default from the config)")
    p.add_argument("--team", default=None, help="team name (default from the config)")
    p.add_argument("--unum-hint", type=int, default=None, help="expected uniform number (checked only)")
    p.add_argument("--goalie", action="store_true", help="connect as the goalie")
    p.add_argument("--formation-dir", default=None, help="directory of the formation files")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--synch", dest="synch", action="store_true", default=None, help="server in synch mode")
    mode.add_argument("--realtime", dest="synch", action="store_false", help="server in real-time mode")
    p.add_argument(
        "--version", type=int, choices=(18, 19), default=None, help="protocol version (default 19)"
    )
    p.add_argument("--belief-dir", default=None, help="write the world-model belief log into this directory")
    p.add_argument("--log-dir", default=None, help="log into DIR/TEAM-UNUM.log instead of stderr")
    p.add_argument("--log-level", default="WARNING", help="DEBUG, INFO, WARNING (default), ERROR")
    p.add_argument("--connect-on-stdin", action="store_true",
                   help="print 'ready', then connect after a line on stdin (launcher use)")  # fmt: skip
    return p


def run_player(args: argparse.Namespace) -> int:
    """Set up, connect, play; returns the exit status (0 = server gone after a game, 2 = failure)."""
    from team.__main__ import DEFAULT_CONFIG

    cfg = load_config(args.config or DEFAULT_CONFIG, formation_dir=args.formation_dir)
    host = args.host or cfg.host
    port = args.port or cfg.port
    team = args.team or cfg.team
    version = args.version or cfg.version
    synch = cfg.synch if args.synch is None else args.synch
    hint = args.unum_hint if args.unum_hint is not None else ("g" if args.goalie else "x")
    try:
        setup_logging(args.log_level, args.log_dir, f"{team}-{hint}")
    except ValueError as exc:
        raise PlayerExit(str(exc)) from None

    # heavy imports and formation loading happen before connecting (the launcher starts all in parallel)
    from team.agent import Agent, load_formations
    from team.connection import Connection, ServerError
    from team.parse import parse
    from team.world.world_model import WorldModel

    formations = load_formations(cfg)
    from team.tactics.valuation import HAND, load_valuation

    # (the config has checked the file already)
    valuation = load_valuation(cfg.possession_value) if cfg.possession_value else HAND
    if args.connect_on_stdin:
        print("ready", flush=True)
        if not sys.stdin.readline():
            raise PlayerExit("launcher went away before connecting", status=0)

    conn = Connection(host, port, team, version=version, goalie=args.goalie, timeout=cfg.server_timeout)
    try:
        reply = conn.connect()
    except ServerError as exc:
        raise PlayerExit(f"cannot join {team} at {host}:{port}: {exc}") from None
    except OSError as exc:
        raise PlayerExit(f"cannot reach {host}:{port}: {exc.strerror or exc}") from None
    side = getattr(reply, "side", None) or getattr(conn, "side", "?")
    unum = getattr(reply, "unum", None) or getattr(conn, "unum", 0)
    if args.unum_hint is not None and unum != args.unum_hint:
        log.warning("server gave uniform number %s, expected %s", unum, args.unum_hint)
    print(f"connected {side} {unum}", flush=True)
    log.info("connected as %s %s on side %s (protocol %s, %s mode)", team, unum, side, version,
             "synch" if synch else "real-time")  # fmt: skip

    params = conn.params
    world = WorldModel(team, side=side, unum=unum, goalie=args.goalie, server=params.server,
                       player_types=params.types)  # fmt: skip
    agent = Agent(formations, unum=unum, goalie=args.goalie, valuation=valuation)
    belief = None
    if args.belief_dir:
        from team.replay.belief import BeliefWriter

        belief = BeliefWriter(args.belief_dir, team, unum, mirror=side == "r")
    loop = PlayerLoop(
        conn, world, agent, parse, synch=synch, server_timeout=cfg.server_timeout, belief=belief
    )
    for text in getattr(conn, "pending", ()) or ():  # datagrams the connection read during the handshake
        loop.handle(text)
    gc.collect()
    gc.freeze()
    status = 0
    try:
        loop.run()
    except PlayerExit as exc:
        log.info("%s", exc)
        if exc.status or not args.connect_on_stdin:  # under the launcher, it reports the team's end
            print(f"player {team}-{unum}: {exc}", file=sys.stderr)
        status = exc.status
    except KeyboardInterrupt:
        log.info("stopped by signal")
    except ServerError as exc:
        log.warning("%s", exc)
        print(f"player {team}-{unum}: {exc}", file=sys.stderr)
        status = 2
    finally:
        with contextlib.suppress(OSError):
            conn.bye()  # first: the server frees the slot even if what follows is cut short
        timing_log.info("%s", loop.timer.summary())
        if args.log_dir:
            with contextlib.suppress(OSError):
                loop.timer.dump(Path(args.log_dir) / f"{team}-{unum}.timing")
        if belief is not None:
            belief.close()
    return status


def main(argv: list[str] | None = None) -> int:
    """Entry point: one line on stderr and status 2 for every expected failure, never a traceback."""
    args = build_parser().parse_args(argv)
    stop_on_signals()  # also when started in the background with SIGINT ignored
    try:
        return run_player(args)
    except (ConfigError, PlayerExit) as exc:
        print(f"player: {exc}", file=sys.stderr)
        return getattr(exc, "status", 2)
    except KeyboardInterrupt:
        return 0


if __name__ == "__main__":
    sys.exit(main())
