#!/usr/bin/env python3
"""Writes the damaged inputs of the hostile-use table into a scratch directory.

usage: gen.py OUT_DIR MODEL.ckpt CLIPS.bin

MODEL.ckpt and CLIPS.bin are valid files (the committed model, a clip set motion-prep just
wrote); every output is a copy with one defect and a valid CRC, in the container format of
common/include/strider/common/tensor_file.h.
"""
import json
import math
import os
import struct
import sys
import zlib


def read(path):
    b = open(path, "rb").read()
    magic, version = b[:8], struct.unpack("<I", b[8:12])[0]
    hlen = struct.unpack("<Q", b[12:20])[0]
    header = json.loads(b[20:20 + hlen])
    data = bytearray(b[20 + hlen:-4])
    return magic, version, header, data


def write(path, magic, version, header, data):
    h = json.dumps(header).encode()
    body = magic + struct.pack("<I", version) + struct.pack("<Q", len(h)) + h + bytes(data)
    open(path, "wb").write(body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF))


def tensor(header, name):
    return next(t for t in header["tensors"] if t["name"] == name)


def variant(src, dst, change):
    magic, version, header, data = read(src)
    change(header, data)
    write(dst, magic, version, header, data)


def main():
    out, model, clips = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    m = lambda name: os.path.join(out, name)

    def meta(**kv):
        def change(h, d):
            h["meta"].update(kv)
        return change

    def config(**kv):
        def change(h, d):
            h["meta"]["config"].update(kv)
        return change

    def nan_in(name, value=float("nan")):
        def change(h, d):
            d[tensor(h, name)["offset"]:tensor(h, name)["offset"] + 4] = struct.pack("<f", value)
        return change

    def alias(name, onto):
        def change(h, d):
            tensor(h, name)["offset"] = tensor(h, onto)["offset"]
        return change

    # Clip sets.
    variant(clips, m("clips-channels0.bin"), meta(channels=0))
    variant(clips, m("clips-channels3.bin"), meta(channels=3))
    variant(clips, m("clips-window1.bin"), meta(window=1))
    variant(clips, m("clips-fps.bin"), meta(fps=1e9))

    def drop_label(h, d):
        h["meta"]["labels"] = h["meta"]["labels"][:-1]
    variant(clips, m("clips-labels.bin"), drop_label)
    variant(clips, m("clips-overlap.bin"), alias("stats.std", "stats.mean"))
    variant(clips, m("clips-nan.bin"), nan_in("windows"))
    # Models.
    variant(model, m("model-hidden1000.ckpt"), config(hidden=1000))
    variant(model, m("model-hidden100000.ckpt"), config(hidden=100000))
    variant(model, m("model-hidden2e9.ckpt"), config(hidden=2000000000))
    variant(model, m("model-hidden-negative.ckpt"), config(hidden=-5))
    variant(model, m("model-channels.ckpt"), meta(channels=1000000))
    variant(model, m("model-fps1e-9.ckpt"), meta(fps=1e-9))
    variant(model, m("model-fps0.ckpt"), meta(fps=0))
    variant(model, m("model-window7.ckpt"), meta(window=7))
    variant(model, m("model-nan.ckpt"), nan_in("ae.dec.bias"))
    variant(model, m("model-inf.ckpt"), nan_in("reg.conv3.weight", float("inf")))
    variant(model, m("model-overlap.ckpt"), alias("ae.enc.bias", "ae.enc.weight"))
    variant(model, m("model-noweights.ckpt"),
            lambda h, d: h.update(tensors=[t for t in h["tensors"] if t["name"] != "ae.dec.weight"]))


if __name__ == "__main__":
    main()
