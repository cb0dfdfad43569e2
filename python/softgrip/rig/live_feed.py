"""The receiving end of ``softgrip-rig --publish HOST:PORT`` (docs/views.md): UDP datagrams of
the run's record, decoded into the record's rows.

Datagrams (cpp/include/softgrip/rt/record_publisher.hpp, little-endian): a 12-byte prefix
``SGRL``, version (1), kind, 0, run id (u32); kind 1 carries the record's CSV header block
(the same text the log file starts with, parsed here by :mod:`softgrip.rig.record`'s own header
reader), kind 2 rows: first row index (u64), rows (u32), columns (u32), then float64 values in
the record's column order. Row ``i`` is data line ``i`` of the rig's log.

A datagram that is not the feed's (another magic, version, a size that does not add up) is
counted in :attr:`FeedReceiver.malformed` and ignored; rows that arrive before the header are
kept until it comes; a new run id starts over.
"""

from __future__ import annotations

import select
import socket
import struct
import threading
import time
from typing import Optional

import numpy as np

from .record import Record, _parse

__all__ = ["FeedReceiver", "FEED_VERSION", "parse_address"]

MAGIC = b"SGRL"
FEED_VERSION = 1
HEADER, ROWS = 1, 2
_PREFIX = struct.Struct("<4sBBHI")
_ROWS = struct.Struct("<QII")


def parse_address(text: str) -> tuple[str, int]:
    """``HOST:PORT`` -> (host, port). @raise ValueError naming the text."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 <= int(port) <= 65535:
        raise ValueError(f"'{text}': expected HOST:PORT (e.g. 127.0.0.1:47300)")
    return host, int(port)


class FeedReceiver:
    """Binds ``address`` and collects the feed's rows (:meth:`poll` reads what has arrived).

    ``rows`` maps row index -> values (one per column, the record's order); :attr:`record`
    is the layout (no rows) once a header came; :meth:`to_record` the rows so far as a record.
    """

    def __init__(self, address: str = "127.0.0.1:0", rcvbuf: int = 1 << 22):
        host, port = parse_address(address)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        self.sock.bind((host, port))
        self.sock.setblocking(False)
        self.port: int = self.sock.getsockname()[1]
        self.run_id: Optional[int] = None
        self.header: Optional[str] = None
        self.record: Optional[Record] = None
        self.rows: dict[int, np.ndarray] = {}
        self.datagrams = 0
        self.malformed = 0
        self.last_datagram: Optional[float] = None  # time.monotonic() of the newest datagram
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def start(self) -> "FeedReceiver":
        """Receive in a background thread from now on (a drawing main thread then never makes the
        socket's buffer overflow); :meth:`to_record` may be called meanwhile."""
        def loop():
            while not self._stop.is_set():
                self.poll(0.05)

        self._thread = threading.Thread(target=loop, name="softgrip-view-feed", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop the background thread (:meth:`start`), if any; what arrived stays."""
        if self._thread is not None:
            self._stop.set()
            self._thread.join()
            self._thread = None

    def close(self) -> None:
        self.stop()
        self.sock.close()

    def __enter__(self) -> "FeedReceiver":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def poll(self, timeout: float = 0.0) -> int:
        """Reads every datagram waiting (waiting up to ``timeout`` s for the first); returns how many."""
        if timeout > 0 and not select.select([self.sock], [], [], timeout)[0]:
            return 0
        n = 0
        while True:
            try:
                data = self.sock.recv(1 << 16)
            except BlockingIOError:
                return n
            with self._lock:
                self.datagrams += 1
                self.last_datagram = time.monotonic()
                self.feed(data)
            n += 1

    def feed(self, data: bytes) -> None:
        """One datagram."""
        if len(data) < _PREFIX.size:
            self.malformed += 1
            return
        magic, version, kind, _, run_id = _PREFIX.unpack_from(data)
        if magic != MAGIC or version != FEED_VERSION or kind not in (HEADER, ROWS):
            self.malformed += 1
            return
        if run_id != self.run_id:  # a new run (or the first): start over
            self.run_id, self.header, self.record, self.rows = run_id, None, None, {}
        if kind == HEADER:
            self._header(data[_PREFIX.size:])
        else:
            self._rows(data[_PREFIX.size:])

    def _header(self, body: bytes) -> None:
        text = body.decode("utf-8", errors="replace")
        if text == self.header:
            return
        try:
            self.record = _parse("feed", text)
        except ValueError:
            self.malformed += 1
            return
        self.header = text
        width = len(self.record.units)
        self.rows = {i: r for i, r in self.rows.items() if r.size == width}  # (rows that came before it)

    def _rows(self, body: bytes) -> None:
        if len(body) < _ROWS.size:
            self.malformed += 1
            return
        first, count, width = _ROWS.unpack_from(body)
        values = np.frombuffer(body, dtype="<f8", offset=_ROWS.size)
        if width == 0 or values.size != count * width or (self.record is not None and width != len(self.record.units)):
            self.malformed += 1
            return
        for j, row in enumerate(values.reshape(count, width)):
            self.rows[first + j] = row.copy()

    def to_record(self, last_seconds: Optional[float] = None) -> Optional[Record]:
        """The rows received so far in index order as a record (its last ``last_seconds`` of
        time when given); None before the header came."""
        with self._lock:
            if self.record is None:
                return None
            names = list(self.record.units)
            idx = sorted(self.rows)
            if last_seconds is not None and idx:
                t = np.array([self.rows[i][0] for i in idx])
                idx = idx[int(np.searchsorted(t, t[-1] - last_seconds)):]
            data = np.array([self.rows[i] for i in idx]).reshape(len(idx), len(names))
        return Record({nm: np.ascontiguousarray(data[:, j]) for j, nm in enumerate(names)}, dict(self.record.units),
                      self.record.fingers, self.record.segments, self.record.space, self.record.groups,
                      dict(self.record.settings), {}, f"feed :{self.port}", self.record.version)

    def indices(self) -> np.ndarray:
        """The indices of the rows received (the log's data lines), ascending."""
        with self._lock:
            return np.array(sorted(self.rows), dtype=np.int64)
