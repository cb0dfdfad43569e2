"""Hypothesis strategies for every wire-protocol message (docs/protocol.md), shared by the
serial-framing and the CAN/DBC tests; they differ only in how wide a channel count is.
SensorFrame and ValveCommand carry any channel count 1..16 (K fingers x n segments)."""

from hypothesis import strategies as st

u8, u16, u32 = (st.integers(0, 2**k - 1) for k in (8, 16, 32))
MAX_CHANNELS = 16
channel_counts = st.integers(1, MAX_CHANNELS)
# a HelloAck's build target: 0..24 printable ASCII characters without a space
targets = st.text(alphabet=st.characters(min_codepoint=0x21, max_codepoint=0x7E), max_size=24)


def messages(count_bits: int = 16):
    """Any message as a dict; flex/pressure/valve counts have `count_bits` bits (CAN: 12)."""
    count = st.integers(0, 2**count_bits - 1)

    def counts(n):
        return st.lists(count, min_size=n, max_size=n)

    sensor = channel_counts.flatmap(lambda n: st.fixed_dictionaries({
        "type": st.just("SensorFrame"), "seq": u16, "board_time_us": u32, "flex": counts(n),
        "pressure": counts(n), "status": st.integers(0, 7)}))  # bits 3-15 reserved
    valve = channel_counts.flatmap(lambda n: st.fixed_dictionaries({
        "type": st.just("ValveCommand"), "seq": u16, "valve": counts(n)}))
    return st.one_of(
        st.fixed_dictionaries({"type": st.just("Hello"), "seq": u16, "version": u16, "flags": u16}),
        st.fixed_dictionaries({"type": st.just("HelloAck"), "seq": u16, "version": u16, "n_flex": channel_counts,
                               "n_pressure": channel_counts, "n_valves": channel_counts, "sample_rate_hz": u16,
                               "target": targets}),
        sensor,
        valve,
        st.fixed_dictionaries({"type": st.just("Vent"), "seq": u16}),
        st.fixed_dictionaries({"type": st.just("Heartbeat"), "seq": u16, "time_us": u32,
                               "state": st.integers(0, 3), "error_count": u8}),
        st.fixed_dictionaries({"type": st.just("Error"), "seq": u16, "code": u16, "detail": u16}),
    )
