"""The team processes' signal handling: the first signal stops, a second one does not cut the clean-up."""

from __future__ import annotations

import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent(
    """
    import os, signal, time
    from team.process import stop_on_signals

    stop_on_signals()
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(5)
        print("not interrupted")
    except KeyboardInterrupt:
        # the launcher's SIGTERM arrives while the player is leaving (its bye is in here)
        os.kill(os.getpid(), signal.SIGTERM)
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.1)
        print("cleaned up")
    """
)


def test_first_signal_interrupts_and_later_ones_do_not_cut_the_clean_up() -> None:
    proc = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["cleaned", "up"]
