#!/usr/bin/python3
"""Writes the fuzz targets' seed corpus (tests/fuzz/corpus/<target>/): link Envelopes of
several kinds (serialized by Debian's python3-protobuf from proto/link.proto), the same
as frames on the wire (COBS of payload + CRC-32, then 0x00), a fixture model trained by
`apprentice fixture train`, and scenario files. Run from the repository root:

    scripts/fuzz_corpus.py --apprentice build/bin/apprentice
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile
import zlib


def cobs(data):
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
            if len(block) == 254:
                out += bytes([255]) + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out)


def frame(payload):
    return cobs(payload + struct.pack("<I", zlib.crc32(payload) & 0xFFFFFFFF)) + b"\0"


def fill(msg, depth=0):
    """Sets every field of msg (one element per repeated field, nested messages two deep)."""
    from google.protobuf.descriptor import FieldDescriptor as F
    for f in msg.DESCRIPTOR.fields:
        if f.containing_oneof is not None and depth == 0:
            continue
        rep = f.label == F.LABEL_REPEATED
        if f.type == F.TYPE_MESSAGE:
            if depth < 2:
                fill(getattr(msg, f.name).add() if rep else getattr(msg, f.name), depth + 1)
            continue
        if f.type in (F.TYPE_DOUBLE, F.TYPE_FLOAT):
            v = 0.25
        elif f.type == F.TYPE_BOOL:
            v = True
        elif f.type == F.TYPE_STRING:
            v = "a"
        elif f.type == F.TYPE_BYTES:
            v = b"\x01\x00\x02"
        elif f.type == F.TYPE_ENUM:
            v = f.enum_type.values[-1].number
        else:
            v = 3
        if rep:
            getattr(msg, f.name).append(v)
        else:
            setattr(msg, f.name, v)


def envelopes(gen):
    sys.path.insert(0, gen)
    from proto import link_pb2 as L  # noqa: E402
    out = {}
    body = L.Envelope.DESCRIPTOR.oneofs_by_name["body"]
    for f in body.fields:
        e = L.Envelope(seq=f.number, ack=f.number - 1)
        getattr(e, f.name).SetInParent()
        fill(getattr(e, f.name), 1)
        out[f.name] = e
    return {k: v.SerializeToString() for k, v in out.items()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--apprentice", default="build/bin/apprentice")
    ap.add_argument("--out", default="tests/fuzz/corpus")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        gen = os.path.join(tmp, "gen")
        os.makedirs(os.path.join(gen, "proto"))
        open(os.path.join(gen, "proto", "__init__.py"), "w").close()
        subprocess.check_call(["protoc", "-I.", "--python_out=" + gen, "proto/link.proto", "proto/grasp.proto"])
        env = envelopes(gen)
        for target in ("link_envelope", "frame_decoder", "firmware_link", "link_auth", "fixture_model",
                       "scenario_json"):
            os.makedirs(os.path.join(a.out, target), exist_ok=True)
        for name, payload in env.items():
            open(os.path.join(a.out, "link_envelope", name), "wb").write(payload)
            open(os.path.join(a.out, "frame_decoder", name), "wb").write(frame(payload))
        # The firmware's input: length-prefixed payloads, each sent as a frame.
        for name, payload in env.items():
            open(os.path.join(a.out, "firmware_link", name), "wb").write(bytes([len(payload)]) + payload)
        order = ["teleop", "joint_move", "stop", "cartesian_move", "set_param", "model_chunk", "reset"]
        open(os.path.join(a.out, "firmware_link", "session"), "wb").write(
            b"".join(bytes([len(env[k])]) + env[k] for k in order if k in env and len(env[k]) < 256))
        # The authenticated link's input: mode, length, bytes; mode 0 sealed with the key, 1 plain,
        # 2 claiming to be authenticated, 3 the previous frame again.
        for name, payload in env.items():
            if len(payload) < 256:
                open(os.path.join(a.out, "link_auth", name), "wb").write(
                    bytes([0, len(payload)]) + payload + bytes([3, 0]) + bytes([1, len(payload)]) + payload)
        open(os.path.join(a.out, "link_auth", "session"), "wb").write(
            b"".join(bytes([0, len(env[k])]) + env[k] for k in order if k in env and len(env[k]) < 256))
        stream = b"".join(frame(p) for p in env.values())
        open(os.path.join(a.out, "frame_decoder", "stream"), "wb").write(b"\0\0" + stream[:40] + b"\0" + stream)
        # A fixture model: one recorded demonstration of `following`, trained.
        demos = os.path.join(tmp, "demos")
        subprocess.check_call([a.apprentice, "fixture", "record", "--scenario", "following", "--demos", "1",
                               "--out", demos], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        model = os.path.join(a.out, "fixture_model", "following.pb")
        subprocess.check_call([a.apprentice, "fixture", "train", demos, "--out", model], stdout=subprocess.DEVNULL)
        scenarios = {
            "following": {"name": "following", "waypoints": [[0.40, -0.20, 0.10], [0.40, 0.10, 0.10],
                                                              [0.40, 0.10, 0.30], [0.65, 0.10, 0.30],
                                                              [0.65, 0.10, 0.10]]},
            "detour": {"waypoints": [[0.4, -0.2, 0.1], [0.4, 0.1, 0.1]],
                       "detour": [[0.4, -0.2, 0.1], [0.4, -0.1, 0.2], [0.4, 0.1, 0.1]]},
            "bad_key": {"waypoints": [[0, 0, 0.1], [0.1, 0, 0.1]], "speed": 1},
        }
        for name, sc in scenarios.items():
            open(os.path.join(a.out, "scenario_json", name + ".json"), "w").write(json.dumps(sc))
    print("corpus written to", a.out)


if __name__ == "__main__":
    main()
