#!/usr/bin/env python3
"""From a good slump-dem checkpoint, write a truncated copy (half of it), a
copy whose header announces format version 99, and copies with bytes
flipped in the middle of the data, for the bad-input tests.
usage: make_bad_checkpoints.py GOOD TRUNCATED WRONG_VERSION [FLIPPED]"""
import struct
import sys

good, truncated, wrong = sys.argv[1:4]
data = open(good, "rb").read()
assert data[:8] == b"SLUMPDEM", "not a slump-dem checkpoint"
open(truncated, "wb").write(data[: len(data) // 2])
version = struct.unpack("<I", data[8:12])[0]
assert version != 99, "the wrong version must differ from the file's"
open(wrong, "wb").write(data[:8] + struct.pack("<I", 99) + data[12:])
if len(sys.argv) > 4:
    # One byte in the middle of the data and one near its end flipped: the
    # length is right, only the checksum can tell.
    flipped = bytearray(data)
    for k in (len(data) // 2, len(data) - 9):
        flipped[k] ^= 0x5A
    open(sys.argv[4], "wb").write(bytes(flipped))
