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


def small_png(w, h):
    """An RGB PNG of w x h: a coloured box with a second one inside (zlib, no imaging library)."""
    rows = b""
    for y in range(h):
        row = b"\0"
        for x in range(w):
            inner = w // 3 <= x < 2 * w // 3 and h // 3 <= y < 2 * h // 3
            outer = w // 6 <= x < 5 * w // 6 and h // 6 <= y < 5 * h // 6
            row += bytes((200, 30, 90) if inner else (40, 160, 220) if outer else (0, 0, 0))
        rows += row
    chunk = lambda kind, data: (struct.pack(">I", len(data)) + kind + data +
                                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def small_bmp(w, h):
    """A 24-bit BMP of w x h, a gradient."""
    stride = (3 * w + 3) // 4 * 4
    pixels = b"".join(bytes((x * 30 % 256, y * 40 % 256, 128)) * 1 for y in range(h) for x in range(w))
    rows = b"".join(pixels[3 * w * y:3 * w * (y + 1)] + b"\0" * (stride - 3 * w) for y in range(h))
    header = struct.pack("<2sIHHI", b"BM", 54 + len(rows), 0, 0, 54)
    info = struct.pack("<IiiHHIIiiII", 40, w, h, 1, 24, 0, len(rows), 2835, 2835, 0, 0)
    return header + info + rows


def sim_requests(gen, out):
    """Seeds of sim_requests: series of SimRequests (2-byte length, bytes) as a host sends them."""
    sys.path.insert(0, gen)
    from proto import sim_pb2
    def req(i, **body):
        r = sim_pb2.SimRequest(id=i)
        for k, v in body.items():
            if isinstance(v, dict):
                getattr(r, k).CopyFrom(sim_pb2.SimRequest.DESCRIPTOR.fields_by_name[k].message_type._concrete_class(**v))
            else:
                setattr(r, k, v)
        b = r.SerializeToString()
        return struct.pack("<H", len(b)) + b
    box = {"name": "box", "pose": {"position_m": {"x": -0.45, "y": 0.05, "z": 0.05}, "qw": 1}}
    series = {
        "queries": req(1, get_time=True) + req(2, get_poses=True) + req(3, get_cameras=True) + req(4, get_operator=True),
        "move_object": req(5, move_object=box) + req(6, get_poses=True),
        "frames": req(7, grab_frame="scene") + req(8, stream_frames={"camera": "scene", "interval_s": 0.004})
                  + req(9, take_frames=0),
        "target": req(10, show_target={"squares_x": 7, "squares_y": 5, "square_m": 0.03,
                                        "pose": {"position_m": {"x": -0.4, "z": 0.3}, "qw": 1}}),
        "glove": req(11, glove_noise_m=0.01) + req(12, stop_operator=True),
    }
    os.makedirs(os.path.join(out, "sim_requests"), exist_ok=True)
    for name, b in series.items():
        open(os.path.join(out, "sim_requests", name), "wb").write(b)


def copy(src, out, target, name=None):
    os.makedirs(os.path.join(out, target), exist_ok=True)
    data = open(src, "rb").read()
    open(os.path.join(out, target, name or os.path.basename(src)), "wb").write(data)


def file_targets(a, tmp, fixture_model):
    """Seeds of the host file loaders' targets: the repository's example files, and files the
    commands write (a glove recording, a fixture run, a camera calibration, an object model,
    images)."""
    copy("examples/task/demonstrations_table_5_5.json", a.out, "task_observations")
    for f in ("scene_5_5_1.json", "scene_5_5_3.json"):
        copy("examples/task/" + f, a.out, "task_scene")
    for f in ("sphere_equator_3.json", "sphere_antipodal_2.json"):
        copy("examples/grasp/" + f, a.out, "grasp_contacts")
    copy("examples/teaching/script.json", a.out, "teaching_script")
    copy(fixture_model, a.out, "fixture_model_file")
    run = lambda *args: subprocess.check_call([a.apprentice, *args], stdout=subprocess.DEVNULL,
                                              stderr=subprocess.DEVNULL)
    gloves = os.path.join(tmp, "gloves")
    run("glove", "synth", "--users", "1", "--per-grasp", "1", "--grasps", "large_diameter,precision_disc", "--out", gloves)
    for grasp in sorted(os.listdir(gloves)):
        for f in sorted(os.listdir(os.path.join(gloves, grasp))):
            copy(os.path.join(gloves, grasp, f), a.out, "glove_recording", grasp + ".pb")
    runs = os.path.join(tmp, "runs")
    run("fixture", "record", "--scenario", "following", "--demos", "1", "--out", runs)
    for f in sorted(os.listdir(runs)):
        if f.endswith(".pb"):
            copy(os.path.join(runs, f), a.out, "fixture_run")
    calibration = os.path.join(tmp, "scene.json")
    run("camera", "calibrate", "--out", calibration, "--speedup", "0")
    copy(calibration, a.out, "camera_calibration")
    os.makedirs(os.path.join(a.out, "image"), exist_ok=True)
    image = small_png(32, 24)
    open(os.path.join(a.out, "image", "small.png"), "wb").write(image)
    open(os.path.join(a.out, "image", "small.bmp"), "wb").write(small_bmp(8, 6))
    photo = "/usr/share/doc/opencv-doc/examples/data/LinuxLogo.jpg"  # a real JPEG (opencv-doc)
    if os.path.exists(photo):
        copy(photo, a.out, "image")
    png = os.path.join(tmp, "object.png")
    open(png, "wb").write(image)
    obj = os.path.join(tmp, "object.pb")
    run("vision", "train", "--image", png, "--name", "box", "--out", obj, "--descriptors", "4d", "--clusters", "8")
    copy(obj, a.out, "vision_object")
    for f in ("sequences_table_5_4.json", "sequences_table_5_7.json", "task_table_5_6.json"):
        copy("examples/task/" + f, a.out, "task_document")
    copy("examples/task_robot/task.json", a.out, "task_document", "task_robot_task.json")
    copy("host/grasp/grasp_mapping.json", a.out, "grasp_mapping")
    for method in ("hmm", "trajectory", "baseline"):
        model = os.path.join(tmp, method + ".pb")
        run("grasp", "train", gloves, "--method", method, "--out", model)
        copy(model, a.out, "grasp_recognizer")
    copy("sim/robot/scenes/tabletop.json", a.out, "sim_scene")
    copy("examples/teaching/demo_scene.json", a.out, "sim_scene")
    os.makedirs(os.path.join(a.out, "operator_options"), exist_ok=True)
    operators = {"thesis_glove": {"glove_noise_m": 0.02},
                 "no_adaptation": {"adaptation_time_s": 0, "glove_noise_m": 0.01, "remnant_ratio": 0.2}}
    for name, o in operators.items():
        open(os.path.join(a.out, "operator_options", name + ".json"), "w").write(json.dumps(o))
    # A taught object: the scene camera learns the default scene's block (360 kB, most of it
    # the appearance model's histograms).
    taught = os.path.join(tmp, "taught")
    run("teach", "objects", "--out", taught, "--speedup", "0")
    copy(os.path.join(taught, "block.table.pb"), a.out, "table_object")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--apprentice", default="build/bin/apprentice")
    ap.add_argument("--out", default="tests/fuzz/corpus")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        gen = os.path.join(tmp, "gen")
        os.makedirs(os.path.join(gen, "proto"))
        open(os.path.join(gen, "proto", "__init__.py"), "w").close()
        subprocess.check_call(["protoc", "-I.", "--python_out=" + gen, "proto/link.proto", "proto/grasp.proto",
                               "proto/sim.proto"])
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
        # A model upload: the image (2-byte length, bytes), then operations (op, n): op 0 the
        # next chunk of n + 1 bytes, 6 a power cut after n bytes, 7 a power cycle.
        image = open(model, "rb").read()
        head = struct.pack("<H", len(image)) + image
        os.makedirs(os.path.join(a.out, "model_upload"), exist_ok=True)
        whole = bytes([0, 255]) * ((len(image) + 255) // 256) + bytes([7, 0])
        open(os.path.join(a.out, "model_upload", "whole"), "wb").write(head + whole)
        open(os.path.join(a.out, "model_upload", "cut_then_whole"), "wb").write(
            head + bytes([0, 255, 6, 64, 0, 255, 0, 255, 7, 0]) + whole + bytes([0, 100, 6, 10, 0, 255, 7, 0]))
        sim_requests(gen, a.out)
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
        file_targets(a, tmp, model)
    print("corpus written to", a.out)


if __name__ == "__main__":
    main()
