#!/usr/bin/env python3
"""Prints the JSON header of a strider tensor file (checkpoint or clip set): meta and the tensor
table, without the labels list unless --labels. Needs python3 alone; instant.
Usage: scripts/model/ckpt-header.py FILE [--labels]"""
import json
import struct
import sys

if len(sys.argv) < 2:
    sys.exit("usage: scripts/model/ckpt-header.py FILE [--labels]")
with open(sys.argv[1], "rb") as f:
    head = f.read(20)
    if len(head) < 20 or head[:6] != b"STRIDR":
        sys.exit(f"error: {sys.argv[1]}: not a strider tensor file")
    (size,) = struct.unpack("<Q", head[12:20])
    header = json.loads(f.read(size))
if "--labels" not in sys.argv:
    header["meta"].pop("labels", None)
    if "skeleton" in header["meta"]:
        header["meta"]["skeleton"] = f"<{len(header['meta']['skeleton'])} bytes of BVH>"
    header["meta"].pop("history", None)
json.dump(header, sys.stdout, indent=1)
print()
