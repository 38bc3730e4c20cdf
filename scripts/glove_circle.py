#!/usr/bin/python3
"""Drives the simulated glove in a circle over the sim endpoint (the live glove input).

Any program can be the person: this one sends the four glove sensors' poses (back of the
hand, thumb, index and little fingertip, robot base frame) 50 times a second, the back of
the hand going round a circle of --radius metres in --period seconds, in the sim endpoint's
framing (COBS of payload + CRC-32, then a 0x00 byte; docs/link.md). The glove plays the
latest pose with its own sensor noise; the firmware's telemetry shows it, and teleoperation
moves the arm with it.

  apprentice-firmware --link tcp://127.0.0.1:0 --sim tcp://127.0.0.1:7001 &
  scripts/glove_circle.py --sim tcp://127.0.0.1:7001 --seconds 8

Needs Debian's python3-protobuf and protoc (the Python classes are generated from
proto/*.proto at start). Prints what it sent and the glove's status at the end as JSON.
"""
import argparse
import json
import math
import os
import socket
import subprocess
import sys
import tempfile
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_messages():
    out = tempfile.mkdtemp(prefix="apprentice-py-")
    subprocess.run(["protoc", "-I" + ROOT, "--python_out=" + out, "proto/sim.proto", "proto/grasp.proto",
                    "proto/link.proto"], check=True)
    open(os.path.join(out, "proto", "__init__.py"), "w").close()  # ahead of any other 'proto' package
    sys.path.insert(0, out)
    from proto import sim_pb2
    return sim_pb2


def cobs_encode(data):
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
    return bytes(out + bytes([len(block) + 1]) + block)


def cobs_decode(data):
    out, i = bytearray(), 0
    while i < len(data):
        code = data[i]
        if code == 0 or i + code > len(data):
            raise ValueError("bad COBS")
        out += data[i + 1:i + code]
        i += code
        if code < 255 and i < len(data):
            out.append(0)
    return bytes(out)


class SimEndpoint:
    def __init__(self, url, pb):
        if not url.startswith("tcp://"):
            sys.exit("--sim must be tcp://HOST:PORT, not " + url)
        host, port = url[len("tcp://"):].rsplit(":", 1)
        self.sock = socket.create_connection((host, int(port)), timeout=10)
        self.pb, self.next_id, self.rx = pb, 1, b""

    def request(self, req):
        req.id = self.next_id
        self.next_id += 1
        payload = req.SerializeToString()
        self.sock.sendall(cobs_encode(payload + zlib.crc32(payload).to_bytes(4, "little")) + b"\0")
        while True:
            while b"\0" not in self.rx:
                chunk = self.sock.recv(65536)
                if not chunk:
                    sys.exit("the simulator closed the sim endpoint")
                self.rx += chunk
            frame, self.rx = self.rx.split(b"\0", 1)
            try:
                raw = cobs_decode(frame)
            except ValueError:
                continue
            body, crc = raw[:-4], int.from_bytes(raw[-4:], "little")
            if len(raw) < 4 or zlib.crc32(body) != crc:
                continue
            resp = self.pb.SimResponse()
            resp.ParseFromString(body)
            if resp.id == req.id:
                if not resp.ok:
                    sys.exit("the simulator refused: " + resp.error)
                return resp


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True, help="the sim endpoint, tcp://HOST:PORT")
    ap.add_argument("--centre", default="-0.45,0.0,0.30", help="x,y,z of the circle's centre (m, base frame)")
    ap.add_argument("--radius", type=float, default=0.05)
    ap.add_argument("--period", type=float, default=4.0, help="seconds per turn")
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--rate", type=float, default=50.0, help="poses per second")
    a = ap.parse_args()
    centre = [float(v) for v in a.centre.split(",")]
    if len(centre) != 3 or not all(math.isfinite(v) for v in centre):
        sys.exit("--centre must be x,y,z")
    if not (0 < a.radius < 1 and a.period > 0 and a.seconds > 0 and 0 < a.rate <= 1000):
        sys.exit("--radius in (0, 1) m, --period, --seconds and --rate (up to 1000) positive")
    pb = load_messages()
    sim = SimEndpoint(a.sim, pb)
    start = time.monotonic()
    sent, last_us = 0, 0
    while True:
        t = time.monotonic() - start
        if t > a.seconds:
            break
        angle = 2 * math.pi * t / a.period
        x, y, z = centre[0] + a.radius * math.cos(angle), centre[1] + a.radius * math.sin(angle), centre[2]
        req = pb.SimRequest()
        pose = req.live_glove.poses.add()
        pose.time_us = int(t * 1e6)
        for dx in (0.0, 0.09, 0.12, 0.10):  # back of the hand, then the fingertips ahead of it
            s = pose.sensors.add()
            s.x_m, s.y_m, s.z_m, s.qw = x + dx, y, z, 1.0
        sim.request(req)
        sent, last_us = sent + 1, pose.time_us
        time.sleep(max(0.0, start + t + 1.0 / a.rate - time.monotonic()))
    req = pb.SimRequest()
    req.live_glove.SetInParent()
    st = sim.request(req).live_glove
    print(json.dumps({"sent": sent, "last_sent_time_us": last_us, "active": st.active, "received": st.received,
                      "stale": st.stale, "latest_time_us": st.latest_time_us}))


if __name__ == "__main__":
    main()
