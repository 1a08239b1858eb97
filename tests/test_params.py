"""ServerParams/PlayerParams/PlayerType: values from the real server_param of the transcript, v19 defaults
from the protocol document's table, derived type values from the documented formulas."""

from __future__ import annotations

import dataclasses
import re

import pytest

from team import messages as m
from team.params import ParamError, PlayerParams, PlayerType, ServerParams, from_messages
from team.parse import parse
from tests.test_parse import transcript_messages

ITEM = re.compile(r"\((\w+) ([^()]*)\)")


@pytest.fixture(scope="module")
def parsed(shared_dir):
    msgs = []
    for client, text in transcript_messages(shared_dir):
        if client == "P1" and text.startswith(("(server_param", "(player_param", "(player_type", "(init")):
            msgs.append(parse(text))
    return msgs


def raw_items(msg_text: str) -> dict[str, str]:
    return dict(ITEM.findall(msg_text))


def field_value(raw: str, current: object) -> object:
    """Independent reading of a raw token in the type of the dataclass default."""
    if isinstance(current, bool):
        return raw == "1"
    if isinstance(current, str):
        return raw.strip('"')
    return type(current)(float(raw)) if isinstance(current, int) else float(raw)


def test_server_params_equal_the_live_message(shared_dir, parsed):
    (text,) = [t for _, t in transcript_messages(shared_dir) if t.startswith("(server_param")]
    raw = raw_items(text)
    sp = ServerParams.from_messages(parsed)
    names = {f.name for f in dataclasses.fields(ServerParams)} - {"extra"}
    assert names == set(raw)  # every v19 parameter has a field, and no field is invented
    assert sp.extra == {}
    defaults = ServerParams()
    for name, value in raw.items():
        assert getattr(sp, name) == field_value(value, getattr(defaults, name)), name
        assert type(getattr(sp, name)) is type(getattr(defaults, name)), name


# The capture ran with these non-default settings (transcript header); every other value is the default.
CAPTURE_OVERRIDES = {"auto_mode", "connect_wait", "half_time", "nr_extra_halfs", "penalty_shoot_outs", "port",
                     "coach_port", "olcoach_port"}  # fmt: skip


def test_defaults_match_the_capture_except_its_overrides(parsed):
    sp, default = ServerParams.from_messages(parsed), ServerParams()
    differing = {
        f.name for f in dataclasses.fields(ServerParams) if getattr(sp, f.name) != getattr(default, f.name)
    }
    assert differing == CAPTURE_OVERRIDES
    assert (default.port, default.coach_port, default.olcoach_port) == (6000, 6001, 6002)
    assert (default.half_time, default.connect_wait, default.auto_mode) == (300, 300, False)


# Hand-copied from rcssserver-protocol.md section 1.2 (the independent oracle for the defaults).
DOC_DEFAULTS = dict(
    simulator_step=100, sense_body_step=100, send_step=150, synch_mode=False, synch_offset=60,
    synch_see_offset=0, half_time=300, extra_half_time=100, nr_normal_halfs=2, nr_extra_halfs=2,
    penalty_shoot_outs=True, golden_goal=False, drop_ball_time=100, player_size=0.3, player_decay=0.4,
    player_rand=0.1, player_speed_max=1.05, player_accel_max=1.0, inertia_moment=5.0,
    dash_power_rate=0.006, min_dash_power=0.0, max_dash_power=100.0, min_dash_angle=-180.0,
    max_dash_angle=180.0, dash_angle_step=1.0, side_dash_rate=0.4, back_dash_rate=0.7, minmoment=-180.0,
    maxmoment=180.0, minneckmoment=-180.0, maxneckmoment=180.0, minneckang=-90.0, maxneckang=90.0,
    stamina_max=8000.0, stamina_inc_max=45.0, stamina_capacity=130600.0, extra_stamina=50.0,
    recover_dec_thr=0.3, recover_dec=0.002, recover_min=0.5, effort_min=0.6, effort_dec_thr=0.3,
    effort_dec=0.005, effort_inc_thr=0.6, effort_inc=0.01, ball_size=0.085, ball_decay=0.94,
    ball_rand=0.05, ball_speed_max=3.0, ball_accel_max=2.7, kick_power_rate=0.027, kickable_margin=0.7,
    kick_rand=0.1, maxpower=100.0, minpower=-100.0, catchable_area_l=1.2, catchable_area_w=1.0,
    catch_probability=1.0, catch_ban_cycle=5, goalie_max_moves=2, min_catch_angle=-90.0,
    max_catch_angle=90.0, tackle_dist=2.0, tackle_back_dist=0.0, tackle_width=1.25, tackle_exponent=6.0,
    tackle_cycles=10, tackle_power_rate=0.027, max_tackle_power=100.0, max_back_tackle_power=0.0,
    tackle_rand_factor=2.0, foul_exponent=10.0, foul_cycles=5, foul_detect_probability=0.5,
    red_card_probability=0.0, visible_angle=90.0, visible_distance=3.0, quantize_step=0.1,
    quantize_step_l=0.01, dist_noise_rate=0.0125, focus_dist_noise_rate=0.0125,
    land_dist_noise_rate=0.00125, land_focus_dist_noise_rate=0.00125, audio_cut_dist=50.0,
    say_msg_size=10, hear_max=1, hear_inc=1, hear_decay=1, point_to_ban=5, point_to_duration=20,
    use_offside=True, offside_active_area_size=2.5, forbid_kick_off_offside=True, free_kick_faults=True,
    back_passes=True, ckick_margin=1.0, illegal_defense_number=0, goal_width=14.02, fullstate_l=False,
    fullstate_r=False, game_log_version=6, wind_force=0.0, fixed_teamname_l="", fixed_teamname_r="",
)  # fmt: skip


def test_defaults_match_the_protocol_document():
    sp = ServerParams()
    for name, want in DOC_DEFAULTS.items():
        assert getattr(sp, name) == want, name
    assert sp.half_time_cycles == 3000  # 300 s of 100 ms cycles
    assert sp.kickable_area == pytest.approx(1.085)  # doc 5.3


def test_player_params_from_the_live_message(shared_dir, parsed):
    (text,) = [t for _, t in transcript_messages(shared_dir) if t.startswith("(player_param")]
    pp = PlayerParams.from_messages(parsed)
    default = PlayerParams()
    raw = raw_items(text)
    assert {f.name for f in dataclasses.fields(PlayerParams)} - {"extra"} == set(raw)
    for name, value in raw.items():
        assert getattr(pp, name) == field_value(value, getattr(default, name)), name
    assert (pp.player_types, pp.pt_max, pp.subs_max, pp.allow_mult_default_type) == (18, 1, 3, False)
    assert pp.random_seed == 1797133392


def test_player_types_and_derived_values(parsed):
    ps = from_messages(parsed)
    assert sorted(ps.types) == [0, 1]
    t0, t1 = ps.types[0], ps.types[1]
    assert t0 == PlayerType(ball_size=ps.server.ball_size)  # type 0 = the defaults
    assert t0.kickable_area == pytest.approx(1.085)
    assert t0.real_speed_max == pytest.approx(1.0)  # 100*0.006*1/(1-0.4) = 1.0 < 1.05
    # type 1, values hand-copied from the transcript line
    assert (t1.player_decay, t1.dash_power_rate, t1.effort_max, t1.kickable_margin) == (
        0.497927, 0.0049086, 0.86552, 0.684782)  # fmt: skip
    assert t1.kickable_area == pytest.approx(0.3 + 0.085 + 0.684782)
    assert t1.dash_accel_max == pytest.approx(100 * 0.0049086 * 0.86552)
    assert t1.real_speed_max == pytest.approx(100 * 0.0049086 * 0.86552 / (1 - 0.497927))
    assert 0.75 <= t1.real_speed_max <= 1.05  # doc 5.6: real top speed in [0.75, 1.05]
    assert t1.catch_area_l_max == pytest.approx(1.2 * 1.20775)
    assert t1.catch_area_l_min == pytest.approx(1.2 * (2 - 1.20775))
    assert t1.extra == {}


def test_real_speed_max_capped_by_player_speed_max():
    fast = PlayerType.from_message(m.PlayerTypeMsg(5, {"player_decay": 0.6, "dash_power_rate": 0.008}))
    assert fast.real_speed_max == 1.05  # 100*0.008/(0.4) = 2.0 > 1.05


def test_unknown_names_go_to_extra_and_bad_values_fail():
    sp = ServerParams.from_message(m.ServerParamMsg({"ball_size": 1, "brand_new": "x", "synch_mode": 1}))
    assert sp.ball_size == 1.0 and isinstance(sp.ball_size, float)
    assert sp.synch_mode is True and sp.extra == {"brand_new": "x"}
    with pytest.raises(ParamError, match=r"server_param: parameter ball_size = 'big' is not a float"):
        ServerParams.from_message(m.ServerParamMsg({"ball_size": "big"}))
    with pytest.raises(ParamError, match="use_offside = 2"):
        ServerParams.from_message(m.ServerParamMsg({"use_offside": 2}))
    with pytest.raises(ParamError, match=r"half_time = 2\.5"):
        ServerParams.from_message(m.ServerParamMsg({"half_time": 2.5}))
    with pytest.raises(ParamError, match="player_type 3: parameter player_decay"):
        PlayerType.from_message(m.PlayerTypeMsg(3, {"player_decay": "x"}))
    pt = PlayerType.from_message(m.PlayerTypeMsg(3, {"future_field": 1.5}))
    assert pt.extra == {"future_field": 1.5} and pt.id == 3


def test_from_messages_without_parameters_gives_defaults():
    ps = from_messages([m.Think()])
    assert ps.server == ServerParams() and ps.player == PlayerParams()
    assert list(ps.types) == [0] and ps.types[0].kickable_area == pytest.approx(1.085)
