"""team.coach without rcssserver: message handling and the CLI against a small fake online-coach port.

Oracles: server datagrams as rcssserver 19 sent them to an online coach (captured live, see the protocol doc
§1.1), the parameter lines of the reference game log (the server writes the same s-expressions it sends), a
fake server enforcing rcssserver's substitution rule (coach.cpp: a type already on the field pt_max times is
refused with ``(warning max_of_that_type_on_field)``), and the assignment recomputed with team.hetero.
"""

from __future__ import annotations

import gzip
import re
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import formations
from team.coach import CoachState, sub_window, tired_plan
from team.hetero import assign_types
from team.params import ServerParams, from_messages
from team.parse import parse

ROOT = Path(__file__).resolve().parent.parent
NORMAL = ROOT / "conf" / "formations" / "normal.yaml"
REF_RCG = Path("reference") / "matches" / "helios-vs-helios-synch-half.rcg.gz"


# ------------------------------------------------------------------------------------------------ CoachState


def test_state_follows_a_captured_exchange() -> None:
    """Datagrams rcssserver 19 sent to an online coach (probe on 127.0.0.1), replies matched in order."""
    st = CoachState()
    for cmd in ["(check_ball)", "(change_player_type 1 5)", "(change_player_type 2 5)",
                "(change_player_type 9 7)", "(change_player_type 3 8)"]:  # fmt: skip
        st.sent(cmd)
    for text in [
        '(hear 0 (p "Foo" 2) "hello")',  # a player's say: ignored
        "(ok check_ball 0 in_field)",
        "(change_player_type 1 5)",  # the broadcast echo comes before the ok
        "(ok change_player_type 1 5)",
        "(warning max_of_that_type_on_field)",
        "(warning no_such_player)",
        "(change_player_type 3 8)",
        "(ok change_player_type 3 8)",
        '(see_global 0 ((g r) 52.5 0) ((b) 0 0 0 0) ((p "Foo" 1 goalie) -3 -37 0 0 0 0))',
    ]:
        st.handle(text + "\x00")
    assert st.awaiting == []
    assert [(r.command, r.ok) for r in st.replies] == [
        ("(check_ball)", True), ("(change_player_type 1 5)", True), ("(change_player_type 2 5)", False),
        ("(change_player_type 9 7)", False), ("(change_player_type 3 8)", True),
    ]  # fmt: skip
    assert st.replies[2].text == "(warning max_of_that_type_on_field)"
    assert st.types == {1: 5, 3: 8} and st.time == 0 and not st.kicked_off
    st.handle("(hear 0 referee kick_off_l)")
    assert st.kicked_off and not st.over
    st.handle("(hear 30 referee time_up)")
    st.handle("(hear 30 referee time_over)")
    assert st.over and st.time == 30


def test_state_time_after_kick_off_and_unmatched_errors() -> None:
    st = CoachState()
    st.sent("(check_ball)")
    st.handle("(ok check_ball 26 in_field)")
    assert st.time == 26 and st.kicked_off
    st.handle("(error illegal_command_form)")  # nothing awaited: kept as a loose error
    st.handle("(change_player_type 4)")  # an opponent's change: type hidden, ignored
    assert st.errors == ["(error illegal_command_form)"] and st.types == {}


# ------------------------------------------------------------------------------------------------ fake server


def reference_param_lines(shared: Path) -> list[str]:
    """server_param, player_param and the 18 player_type lines of the reference game log."""
    lines = []
    with gzip.open(shared / REF_RCG, "rt") as f:
        for line in f:
            if line.startswith(("(server_param ", "(player_param ", "(player_type ")):
                lines.append(line.strip())
            elif line.startswith("(show "):
                break
    return lines


class FakeCoachPort:
    """A UDP online-coach port: answers init/check_ball/change_player_type like rcssserver 19."""

    def __init__(self, params: list[str], team: str = "Foo", players: int = 11, time_now: int = 0,
                 no_team_for: int = 0, types: dict[int, int] | None = None) -> None:  # fmt: skip
        self.init_sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.init_sock.bind(("127.0.0.1", 0))
        self.port = self.init_sock.getsockname()[1]
        self.client = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.client.bind(("127.0.0.1", 0))
        self.params, self.team, self.players, self.time = params, team, players, time_now
        self.no_team_for = no_team_for
        self.types: dict[int, int] = dict(types or {})
        self.mode = "before_kick_off"  # the play mode the fake's substitution rule sees (say() sets it)
        self.used: set[int] | None = None  # types used since the kick-off: those on the field then, and later
        self.received: list[str] = []
        self.addr: tuple[str, int] | None = None
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _send(self, text: str) -> None:
        assert self.addr is not None
        self.client.sendto(text.encode() + b"\x00", self.addr)

    def _run(self) -> None:
        self.init_sock.settimeout(0.05)
        self.client.settimeout(0.05)
        while not self.stop.is_set():
            try:
                data, addr = self.init_sock.recvfrom(65536)
                text = data.rstrip(b"\x00").decode()
                if self.no_team_for > 0:
                    self.no_team_for -= 1
                    self.init_sock.sendto(b"(error no_such_team)\x00", addr)
                elif re.fullmatch(rf"\(init {self.team} \(version 19\)\)", text):
                    self.addr = addr
                    self._send("(init l ok)")
                    for line in self.params:
                        self._send(line)
                    for u, t in sorted(self.types.items()):
                        self._send(f"(change_player_type {u} {t})")
            except TimeoutError:
                pass
            try:
                data, addr = self.client.recvfrom(65536)
            except TimeoutError:
                continue
            text = data.rstrip(b"\x00").decode()
            self.received.append(text)
            self._command(text)

    def _command(self, text: str) -> None:
        if text == "(check_ball)":
            self._send(f"(ok check_ball {self.time} in_field)")
            return
        hit = re.fullmatch(r"\(change_player_type (\d+) (\d+)\)", text)
        if hit:
            u, t = int(hit.group(1)), int(hit.group(2))
            if not 1 <= u <= self.players:
                self._send("(warning no_such_player)")
            elif self.mode == "play_on":
                self._send("(warning cannot_sub_while_playon)")
            elif self.used is not None and t in self.used:  # each type once a match (pt_max 1)
                self._send("(warning no_left_of_that_type)")
            elif any(v == t for w, v in self.types.items() if w != u):  # pt_max = 1, no multiple default
                self._send("(warning max_of_that_type_on_field)")
            else:
                self.types[u] = t
                if self.used is not None:
                    self.used.add(t)
                self._send(f"(change_player_type {u} {t})")
                self._send(f"(ok change_player_type {u} {t})")

    def say(self, text: str) -> None:
        hit = re.fullmatch(r"\(hear \d+ referee (\S+)\)", text)
        if hit:
            self.mode = hit.group(1)
            if self.used is None and self.mode.startswith("kick_off"):
                self.used = set(self.types.values())
        self._send(text)

    def wait_for(self, text: str, timeout: float = 2.0) -> list[str]:
        """All datagrams received once `text` is among them (the reader thread may lag the coach's exit)."""
        deadline = time.monotonic() + timeout
        while text not in self.received and time.monotonic() < deadline:
            time.sleep(0.02)
        return list(self.received)

    def close(self) -> None:
        self.stop.set()
        self.thread.join(2)
        self.init_sock.close()
        self.client.close()


def coach(port: int, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "team.coach", "--host", "127.0.0.1", "--port", str(port), "--team", "Foo",
         "--formation-dir", str(NORMAL.parent), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


def expected_assignment(params: list[str]) -> dict[int, int]:
    ps = from_messages([parse(line) for line in params])
    roles = list(formations.load(str(NORMAL)).roles)
    return assign_types(ps.types, roles, pt_max=ps.player.pt_max)


def test_reference_assignment_gives_no_midfielder_a_slow_type(shared_dir: Path) -> None:
    """Top speeds read from the log's player_type lines by the doc §5.6 formula, not through PlayerType."""
    params = reference_param_lines(shared_dir)
    speed = {}
    for line in params:
        if line.startswith("(player_type "):
            f = {k: float(v) for k, v in re.findall(r"\((\w+) ([-\d.e]+)\)", line)}
            top = 100.0 * f["dash_power_rate"] * f["effort_max"] / (1.0 - f["player_decay"])
            speed[int(f["id"])] = min(f["player_speed_max"], top)
    assert len(speed) == 18 and min(speed.values()) < 0.78  # the game has the too-slow type of the issue
    got = expected_assignment(params)
    roles = formations.load(str(NORMAL)).roles
    mids = [r.unum for r in roles if r.type == "MF"]
    assert len(mids) == 3 and all(speed[got[u]] >= 0.85 for u in mids), {u: speed[got[u]] for u in mids}
    assert len(set(got.values())) == 11  # pt_max 1: every type at most once


@pytest.mark.parametrize(
    "start_types",
    [{}, {2: 5, 3: 6, 4: 7, 5: 8, 6: 9, 7: 10, 8: 11, 9: 12, 10: 13, 11: 14, 1: 15}],
    ids=["fresh", "all-already-changed"],
)
def test_coach_assigns_every_player_and_leaves_at_time_over(
    shared_dir: Path, start_types: dict[int, int]
) -> None:
    params = reference_param_lines(shared_dir)
    assert sum(p.startswith("(player_type") for p in params) == 18
    fake = FakeCoachPort(params, no_team_for=2, types=start_types)
    try:
        proc = coach(fake.port, "--wait", "3")
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "connected l"
        line = proc.stdout.readline().strip()
        expected = expected_assignment(params)
        assert line == "assigned " + " ".join(f"{u}:{t}" for u, t in sorted(expected.items()))
        assert fake.types == expected
        assert fake.received[0] == "(check_ball)"  # asked the time before substituting
        fake.say("(hear 0 referee kick_off_l)")
        fake.say("(hear 30 referee time_over)")
        _, err = proc.communicate(timeout=10)
        assert proc.returncode == 0, err
        assert fake.wait_for("(bye)")[-1] == "(bye)"
        assert "refused" not in err and "WARNING" not in err, err
    finally:
        if proc.poll() is None:
            proc.kill()
        fake.close()


def test_coach_does_not_substitute_a_running_game(shared_dir: Path) -> None:
    fake = FakeCoachPort(reference_param_lines(shared_dir), time_now=120)
    try:
        proc = coach(fake.port)
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "connected l"
        assert proc.stdout.readline().strip() == "assigned none (game already running)"
        fake.say("(hear 3000 referee time_over)")
        proc.communicate(timeout=10)
        assert proc.returncode == 0
        assert not any(c.startswith("(change_player_type") for c in fake.wait_for("(bye)"))
    finally:
        if proc.poll() is None:
            proc.kill()
        fake.close()


def test_missing_players_are_retried_then_reported(shared_dir: Path) -> None:
    """Standalone: players 9-11 never connect; the others get their types, the rest is named."""
    fake = FakeCoachPort(reference_param_lines(shared_dir), players=8)
    try:
        t0 = time.monotonic()
        proc = coach(fake.port, "--wait", "1")
        assert proc.stdout is not None
        proc.stdout.readline()
        line = proc.stdout.readline().strip()
        assert time.monotonic() - t0 >= 1.0
        assert line.endswith("(not assigned: 9 10 11)"), line
        assert len(line.split("(")[0].split()) == 1 + 8
        retries = [c for c in fake.received if c.startswith("(change_player_type 9 ")]
        assert len(retries) >= 2  # tried again while waiting
        fake.say("(hear 30 referee time_over)")
        proc.communicate(timeout=10)
        assert proc.returncode == 0
    finally:
        if proc.poll() is None:
            proc.kill()
        fake.close()


def test_cli_errors_are_one_line(tmp_path: Path) -> None:
    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "team.coach", *args], capture_output=True, text=True,
                              timeout=60)  # fmt: skip

    free = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    free.bind(("127.0.0.1", 0))
    port = free.getsockname()[1]
    free.close()
    r = run("--port", str(port), "--team", "Foo", "--formation-dir", str(NORMAL.parent))
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert f"no rcssserver online-coach port answering at 127.0.0.1:{port}" in r.stderr
    r = run("--team", "way-too-long-team-name", "--port", str(port))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "1-15 characters" in r.stderr, r.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text("team: [1, 2]\n")
    r = run("--config", str(bad), "--port", str(port))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "bad.yaml" in r.stderr, r.stderr
    r = run("--log-level", "LOUD", "--port", str(port))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "LOUD" in r.stderr, r.stderr


# ---------------------------------------------------------------------------------------------- tired players


def test_sub_window_is_the_end_of_normal_time() -> None:
    """half_time is in seconds (10 cycles each at simulator_step 100): 2 halves of 3000 end at 6000."""
    assert sub_window(ServerParams(half_time=300, nr_normal_halfs=2), 1000) == (5000, 6000)
    assert sub_window(ServerParams(half_time=300, nr_normal_halfs=1), 1000) == (2000, 3000)
    assert sub_window(ServerParams(half_time=20, nr_normal_halfs=1), 1000) == (1, 200)  # never at time 0
    assert sub_window(ServerParams(half_time=300, nr_normal_halfs=1), 0) is None
    assert sub_window(ServerParams(half_time=-1, nr_normal_halfs=1), 1000) is None  # unlimited halves


def test_tired_plan_only_at_a_stoppage_inside_the_window() -> None:
    win = (2000, 3000)
    assert tired_plan(2100, "free_kick_l", win, (2, 3, 6), set(), 3) == [2, 3, 6]
    for t, mode in ((2100, "play_on"), (1999, "free_kick_l"), (3000, "free_kick_l"),
                    (2100, "penalty_setup_l"), (2100, "time_over"), (2100, "half_time"), (2100, None),
                    (None, "kick_in_r")):  # fmt: skip
        assert tired_plan(t, mode, win, (2, 3, 6), set(), 3) == [], (t, mode)
    assert tired_plan(2100, "goal_r_3", win, (2, 3, 6), {2}, 1) == [3]  # one sub left
    assert tired_plan(2100, "goal_r_3", win, (2, 3, 6), {2, 3, 6}, 3) == []


def test_substitute_types_are_unused_and_fit_the_role(shared_dir: Path) -> None:
    """The reference game's 18 types, the kick-off's 11 used: the substitutes get three of the other seven,
    each once, and the midfielder one at or above the midfield speed floor (0.85 m/cycle) when one is left."""
    from team.hetero import substitute_types

    params = reference_param_lines(shared_dir)
    ps = from_messages([parse(line) for line in params])
    kick_off = expected_assignment(params)
    used = {t: 1 for t in kick_off.values()}
    roles = {r.unum: r for r in formations.load(str(NORMAL)).roles}
    got = substitute_types(ps.types, [roles[6], roles[2], roles[3]], used)
    free = set(ps.types) - set(kick_off.values())
    assert len(free) == 7 and set(got) == {2, 3, 6}
    assert set(got.values()) <= free and len(set(got.values())) == 3
    speed = {}  # real top speed by the doc §5.6 formula, from the log's lines (not through PlayerType)
    for line in params:
        if line.startswith("(player_type "):
            f = {k: float(v) for k, v in re.findall(r"\((\w+) ([-\d.e]+)\)", line)}
            top = 100.0 * f["dash_power_rate"] * f["effort_max"] / (1.0 - f["player_decay"])
            speed[int(f["id"])] = min(f["player_speed_max"], top)
    if any(speed[t] >= 0.85 for t in free):  # the midfield speed floor holds for substitutes too
        assert speed[got[6]] >= 0.85, {t: speed[t] for t in free}
    assert substitute_types(ps.types, [roles[2]], {t: 1 for t in ps.types}) == {}  # nothing left


def test_coach_substitutes_tired_players_at_the_first_stoppage_late_in_the_game(shared_dir: Path) -> None:
    """The fake refuses substitutions in play_on like rcssserver (cannot_sub_while_playon); the coach waits
    for the window (the reference game is one half of 3000: window 2000..2999 with the default 1000) and a
    stoppage, then sends the configured players (2, 3, 6) with types unused so far (the fake refuses used ones
    like the server, no_left_of_that_type); refused in play_on, again at the next stoppage; once made, never
    again."""
    params = reference_param_lines(shared_dir)
    ps = from_messages([parse(line) for line in params])
    assert (ps.server.half_time_cycles, ps.server.nr_normal_halfs) == (3000, 1)
    fake = FakeCoachPort(params)
    try:
        proc = coach(fake.port, "--wait", "3")
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "connected l"
        proc.stdout.readline()
        kick_off = dict(fake.types)
        n0 = len(fake.received)
        fake.say("(hear 0 referee kick_off_l)")
        fake.say("(hear 1 referee play_on)")
        fake.say("(hear 1500 referee kick_in_r)")  # a stoppage, but too early
        fake.say("(hear 1510 referee play_on)")
        fake.say("(hear 2100 referee play_on)")
        time.sleep(0.5)
        assert not any(c.startswith("(change_player_type") for c in fake.received[n0:])

        def changes(n: int) -> list[str]:
            deadline = time.monotonic() + 3.0
            while len(got := [c for c in fake.received[n0:] if c.startswith("(change_player_type")]) < n:
                assert time.monotonic() < deadline, got
                time.sleep(0.02)
            return got

        # a stoppage over before the commands arrive: the fake is back in play_on and refuses them
        fake._send("(hear 2150 referee kick_in_l)")
        subs = changes(3)
        new = {int(c.split()[1]): int(c.split()[2].rstrip(")")) for c in subs}
        assert list(new) == [2, 3, 6]
        assert len(set(new.values())) == 3 and not set(new.values()) & set(kick_off.values())  # unused types
        for k in range(3):  # players' says heard in between do not resend them
            fake.say(f'(hear {2151 + k} (p "Foo" 4) "k")')
        time.sleep(0.3)
        assert changes(3) == subs
        fake.say("(hear 2200 referee free_kick_l)")  # tried again at the next stoppage
        assert changes(6) == subs + subs
        fake.say("(hear 2300 referee goal_l_1)")  # nothing left to do
        fake.say("(hear 3000 referee time_over)")
        _, err = proc.communicate(timeout=10)
        assert proc.returncode == 0, err
        assert [c for c in fake.received[n0:] if c.startswith("(change_player_type")] == subs + subs
        assert fake.types == kick_off | new
        assert err.count("substituted (type") == 3 and "WARNING" not in err, err
    finally:
        if proc.poll() is None:
            proc.kill()
        fake.close()
