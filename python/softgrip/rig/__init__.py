"""What crosses the rig's boundary: the record of a run (read, written, its v0 conversion) and
its views (message channels, events, MCAP, pandas, the live feed and view), identification's
view of a log, rig.toml's calibration tables, and pure-Python twins of the wire protocol and
the tip datagram."""
