"""Finding and running a local rcssserver: binary lookup, free loopback ports, a managed process; where the
helios-base sparring team is built."""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import socket
import subprocess
import time
from collections.abc import Sequence
from pathlib import Path

# Cycles from the 22nd player's connection to the automatic kick-off (the server's own default). helios-base's
# coach connects after its players and substitutes about 11 cycles later: at 10 (sessions 1-35) the team on
# the right side missed it and played every half on default player types.
KICK_OFF_WAIT = 100

ENV_VAR = "RCSSSERVER"
HELIOS_ENV = "HELIOS_BASE"  # helios-base's build directory (its src/start.sh starts the team)
HELIOS_DEFAULT = "/opt/src/helios-base"


def find_rcssserver() -> str | None:
    """Path of the rcssserver binary: $RCSSSERVER if set (and executable), else the one on PATH."""
    env = os.environ.get(ENV_VAR)
    if env:
        path = shutil.which(env) or (env if os.access(env, os.X_OK) else None)
        return path
    return shutil.which("rcssserver")


def helios_base_dir() -> Path:
    """helios-base's build directory: $HELIOS_BASE if set, else /opt/src/helios-base (may not exist)."""
    return Path(os.environ.get(HELIOS_ENV) or HELIOS_DEFAULT)


def free_udp_port_block(count: int = 3, host: str = "127.0.0.1", attempts: int = 200) -> int:
    """First port of ``count`` consecutive free UDP ports on ``host`` (player, trainer, coach ports)."""
    for _ in range(attempts):
        probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        probe.bind((host, 0))
        base = probe.getsockname()[1]
        probe.close()
        if base + count > 65535:
            continue
        held = []
        try:
            for port in range(base, base + count):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                held.append(s)
                s.bind((host, port))
            return base
        except OSError:
            continue
        finally:
            for s in held:
                s.close()
    raise RuntimeError(f"no block of {count} free UDP ports found on {host}")


class ServerError(RuntimeError):
    """The local rcssserver could not be started or stopped; one-line message."""


def server_args(
    port: int,
    log_dir: str,
    *,
    cycles: int = 3000,
    synch: bool = True,
    connect_wait: int = 600,
    kick_off_wait: int = KICK_OFF_WAIT,
    game_over_wait: int = 5,
    extra: Sequence[str] = (),
) -> list[str]:
    """rcssserver ``server::`` options for one automatic half of ``cycles`` cycles, logging into ``log_dir``.

    ``half_time`` is in seconds (10 cycles each), so ``cycles`` is rounded up to a multiple of 10.
    ``connect_wait`` / ``kick_off_wait`` / ``game_over_wait`` count server cycles (50 ms each before
    kick-off in synch mode) and keep the automatic referee from idling; ``kick_off_wait`` counts from the
    last player's connection and must leave the coaches, who connect last, time for their kick-off
    substitutions (`KICK_OFF_WAIT`).
    """
    if cycles <= 0:
        raise ValueError(f"cycles must be positive, got {cycles}")
    half_time = (cycles + 9) // 10
    opts = {
        "port": port,
        "coach_port": port + 1,
        "olcoach_port": port + 2,
        "synch_mode": int(synch),
        "auto_mode": 1,
        "connect_wait": connect_wait,
        "kick_off_wait": kick_off_wait,
        "game_over_wait": game_over_wait,
        "half_time": half_time,
        "nr_normal_halfs": 1,
        "nr_extra_halfs": 0,
        "penalty_shoot_outs": 0,
        "game_logging": 1,
        "text_logging": 1,
        "game_log_dir": log_dir,
        "text_log_dir": log_dir,
        "game_log_compression": 0,
        "text_log_compression": 0,
        "keepaway_logging": 0,
    }
    return [f"server::{k}={v}" for k, v in opts.items()] + list(extra)


def udp_port_in_use(port: int, host: str = "127.0.0.1") -> bool:
    """True when some process holds UDP ``port`` on ``host`` (i.e. a server is listening there)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind((host, port))
    except OSError:
        return True
    finally:
        s.close()
    return False


def stop_process_group(proc: subprocess.Popen, grace: float = 3.0) -> None:
    """Stop ``proc`` and its process group: SIGINT (lets rcssserver close its logs), then TERM, then KILL."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, grace), (signal.SIGKILL, grace)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        except PermissionError:
            proc.send_signal(sig)
        try:
            proc.wait(timeout=wait)
            break
        except subprocess.TimeoutExpired:
            continue
    # the leader may be gone while children linger in the group
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, signal.SIGKILL)


class LocalServer:
    """A managed rcssserver in its own process group, run in a scratch HOME/working dir.

    rcssserver writes ``~/.rcssserver/*.conf`` on first start; a private HOME keeps that out of the
    user's home. Use as a context manager; ``stop()`` is idempotent and always reaps the group.
    """

    def __init__(
        self,
        binary: str,
        args: Sequence[str],
        port: int,
        workdir: str,
        host: str = "127.0.0.1",
    ) -> None:
        self.binary = binary
        self.args = list(args)
        self.port = port
        self.host = host
        self.workdir = workdir
        self.proc: subprocess.Popen | None = None
        self.output_path = os.path.join(workdir, "rcssserver.out")

    def start(self, ready_timeout: float = 10.0) -> None:
        """Start the server and wait until its player port is bound (ServerError if it dies or stalls)."""
        if udp_port_in_use(self.port, self.host):
            raise ServerError(f"UDP port {self.port} on {self.host} is already in use")
        env = dict(os.environ, HOME=self.workdir)
        out = open(self.output_path, "wb")  # noqa: SIM115 - owned by the child for its lifetime
        try:
            self.proc = subprocess.Popen(
                [self.binary, *self.args],
                cwd=self.workdir,
                env=env,
                stdin=subprocess.DEVNULL,
                stdout=out,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        except OSError as exc:
            raise ServerError(f"cannot start {self.binary}: {exc.strerror or exc}") from None
        finally:
            out.close()
        deadline = time.monotonic() + ready_timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise ServerError(
                    f"rcssserver exited with status {self.proc.returncode} at start: {self.tail_output()}"
                )
            if udp_port_in_use(self.port, self.host):
                return
            time.sleep(0.05)
        self.stop()
        raise ServerError(f"rcssserver did not open UDP port {self.port} within {ready_timeout:.0f} s")

    def tail_output(self, lines: int = 3) -> str:
        """The last lines the server printed, joined by ' | ' (for one-line error messages)."""
        try:
            with open(self.output_path, "rb") as f:
                text = f.read().decode("utf-8", "replace")
        except OSError:
            return ""
        kept = [ln.strip() for ln in text.splitlines() if ln.strip()]
        return " | ".join(kept[-lines:])

    def running(self) -> bool:
        """True while the server process is alive."""
        return self.proc is not None and self.proc.poll() is None

    def wait(self, timeout: float | None = None) -> int | None:
        """Wait for the server to exit by itself; its exit status, or None on timeout."""
        if self.proc is None:
            return None
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self) -> None:
        """Stop the server's process group (idempotent)."""
        if self.proc is not None:
            stop_process_group(self.proc)

    def __enter__(self) -> LocalServer:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
