"""Finding and running a local rcssserver: binary lookup, free loopback ports, a managed process."""

from __future__ import annotations

import os
import shutil
import socket

ENV_VAR = "RCSSSERVER"


def find_rcssserver() -> str | None:
    """Path of the rcssserver binary: $RCSSSERVER if set (and executable), else the one on PATH."""
    env = os.environ.get(ENV_VAR)
    if env:
        path = shutil.which(env) or (env if os.access(env, os.X_OK) else None)
        return path
    return shutil.which("rcssserver")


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
