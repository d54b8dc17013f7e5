"""The serialised model state's documented layout, read and written independently of the code under test.

Tests change one field of a real state and reseal its checksum, to build the states a buggy writer or a
forger would produce, or to set a model up in a chosen state through the public state functions.
"""
from __future__ import annotations

import struct

from safoib_core.parameters import PARAMETERS


class Layout:
    """An independent reader of the serialised state's documented layout (little-endian on this machine):
    the offsets of its fields, so that a test can change one and reseal the checksum (what a buggy writer
    could produce).  Header: "FOSUSPST", format, byte-order mark, version (16 bytes), parameter count,
    the parameters, x0, its derivative, start time, phase, has-model; the model: 13 doubles (time, x1, x2,
    v1, v2, a1, a2, frac, x0, the previous step's input and length, b, command), mode, switch and transition
    counts, memory kind, then the fast memory (size, vector, recent count, their lengths, starts, ends, ages,
    the cached substep lengths); last an FNV-1a checksum of everything before it."""

    DOUBLES = ("time", "x1", "x2", "v1", "v2", "a1", "a2", "frac", "x0", "x0_previous", "previous_duration", "b",
               "command")

    def __init__(self, blob: bytes):
        self.blob = bytearray(blob)
        self.count = struct.unpack_from("<I", blob, 32)[0]
        self.parameters = 36
        self.model = self.parameters + 8 * self.count + 8 + 8 + 8 + 4 + 4
        self.mode = self.model + 8 * len(self.DOUBLES)
        self.memory = self.mode + 4 + 8 + 8 + 4

    def put(self, offset: int, fmt: str, value) -> "Layout":
        struct.pack_into("<" + fmt, self.blob, offset, value)
        return self

    def double(self, name: str, value: float) -> "Layout":
        return self.put(self.model + 8 * self.DOUBLES.index(name), "d", value)

    def parameter(self, name: str, value: float) -> "Layout":
        return self.put(self.parameters + 8 * [p.name for p in PARAMETERS].index(name), "d", value)

    def time(self) -> float:
        return struct.unpack_from("<d", self.blob, self.model)[0]

    def memory_vector(self, i: int, value: float) -> "Layout":
        """Set entry ``i`` of the fast memory's history vector."""
        return self.put(self.memory + 4 + 8 * i, "d", value)

    def recent(self) -> int:
        """The fast memory's number of recent intervals."""
        size = struct.unpack_from("<i", self.blob, self.memory)[0]
        return struct.unpack_from("<i", self.blob, self.memory + 4 + 8 * size)[0]

    def newest_interval(self, which: str, value: float) -> "Layout":
        """Set the start or end value of the fast memory's newest interval (one recent interval kept)."""
        size = struct.unpack_from("<i", self.blob, self.memory)[0]
        recent = self.recent()
        starts = self.memory + 4 + 8 * size + 4 + 8 * recent
        return self.put(starts + (8 * recent if which == "end" else 0) + 8 * (recent - 1), "d", value)

    def sealed(self) -> bytes:
        body = bytes(self.blob[:-8])
        value = 1469598103934665603
        for byte in body:
            value = ((value ^ byte) * 1099511628211) % 2 ** 64
        return body + struct.pack("<Q", value)


def edited(blob: bytes, change) -> bytes:
    """``blob`` with ``change(Layout)`` applied and the checksum resealed."""
    return change(Layout(blob)).sealed()
