"""Hypothesis strategies for every wire-protocol message (docs/protocol.md), shared by the
serial-framing and the CAN/DBC tests; they differ only in how wide a channel count is."""

from hypothesis import strategies as st

u8, u16, u32 = (st.integers(0, 2**k - 1) for k in (8, 16, 32))


def messages(count_bits: int = 16):
    """Any message as a dict; flex/pressure/valve counts have `count_bits` bits (CAN: 12)."""
    counts = st.lists(st.integers(0, 2**count_bits - 1), min_size=4, max_size=4)
    return st.one_of(
        st.fixed_dictionaries({"type": st.just("Hello"), "seq": u16, "version": u16, "flags": u16}),
        st.fixed_dictionaries({"type": st.just("HelloAck"), "seq": u16, "version": u16, "n_flex": u8,
                               "n_pressure": u8, "n_valves": u8, "sample_rate_hz": u16}),
        st.fixed_dictionaries({"type": st.just("SensorFrame"), "seq": u16, "board_time_us": u32,
                               "flex": counts, "pressure": counts,
                               "status": st.integers(0, 7)}),  # bits 3-15 reserved
        st.fixed_dictionaries({"type": st.just("ValveCommand"), "seq": u16, "valve": counts}),
        st.fixed_dictionaries({"type": st.just("Vent"), "seq": u16}),
        st.fixed_dictionaries({"type": st.just("Heartbeat"), "seq": u16, "time_us": u32,
                               "state": st.integers(0, 3), "error_count": u8}),
        st.fixed_dictionaries({"type": st.just("Error"), "seq": u16, "code": u16, "detail": u16}),
    )
