"""The real RigLoop (C++) against boards whose seqs, timestamps and versions hypothesis
chooses, on a stepped host clock with host stalls where hypothesis puts them
(softgrip._core.io.run_scripted_loop). Whatever the board sends:

- every valve command lies in [0, p_max];
- consecutive commands differ by at most the slope limit times the host time between them
  (capped at the watchdog): the board cannot buy a pressure step with its timestamps;
- the controller is only ever stepped with a dt in [half a period, the watchdog], on a board
  time that never goes back.
"""
from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from softgrip import _core

RATE = 20.0  # bar/s
WATCHDOG_MS = 20.0
V = _core.io.PROTOCOL_VERSION

seq_step = st.sampled_from([1] * 12 + [0, -1, -3, 2, 5, 40000])
time_step = st.one_of(st.sampled_from([1000] * 12 + [0, -1, 400, 600, 2000, 25000]),
                      st.integers(-(2**31), 2**31 - 1))


def frame(seq: int, t_us: int, status: int = 0) -> dict:
    return {"type": "SensorFrame", "seq": seq % 65536, "board_time_us": t_us % 2**32,
            "flex": [2448, 2448, 0, 0], "pressure": [400, 400, 0, 0], "status": status}


@st.composite
def boards(draw):
    n = draw(st.integers(20, 250))
    script = [(0.0, V, {"type": "HelloAck", "seq": 0, "version": V, "n_flex": 4, "n_pressure": 4,
                        "n_valves": 4, "sample_rate_hz": 1000, "target": "scripted"})]
    seq, t_us = 0, 0
    for k in range(n):
        seq += draw(seq_step)
        t_us += draw(time_step)
        status = 1 if draw(st.integers(0, 30)) == 0 else 0  # now and then an ADC overrun
        version = V + 1 if draw(st.integers(0, 400)) == 0 else V
        script.append((0.0013 + 0.001 * k, version, frame(seq, t_us, status)))
    commands = draw(st.lists(st.tuples(st.floats(-1.0, 3.0), st.floats(-1.0, 3.0)), min_size=1, max_size=20))
    lateness = draw(st.lists(st.sampled_from([0.0] * 8 + [0.4, 2.5, 15.0, 40.0]), max_size=300))
    return script, commands, lateness


@settings(max_examples=300, deadline=None)
@given(boards())
def test_commands_never_step_faster_than_the_slope_limit_on_host_time(board):
    script, commands, lateness = board
    r = _core.io.run_scripted_loop(script, commands, duration=0.3, rate_limit_bar_per_s=RATE,
                                   watchdog_ms=WATCHDOG_MS, max_out_of_sequence=1000, lateness_ms=lateness)
    count = 1.0 / r["counts_per_bar"]
    cmds = []
    for t, m in r["sent"]:
        if m["type"] == "Vent":
            break  # venting opens the chambers at once, by design
        if m["type"] == "ValveCommand":
            cmds.append((t, [c / r["counts_per_bar"] for c in m["valve"][:2]]))
    prev_t, prev = (cmds[0][0] - 0.001, [0.0, 0.0]) if cmds else (0.0, [0.0, 0.0])
    for t, bar in cmds:
        dt = min(t - prev_t, WATCHDOG_MS * 1e-3)
        for i in range(2):
            assert -1e-12 <= bar[i] <= r["p_max"] + count
            assert abs(bar[i] - prev[i]) <= RATE * dt + count + 1e-12, (t, prev, bar, dt)
        prev_t, prev = t, bar
    last_t = -1.0
    for dt, t in r["steps"]:
        assert 0.0005 <= dt <= WATCHDOG_MS * 1e-3, dt
        assert t >= last_t
        last_t = t
