#!/usr/bin/env python3
"""The Cortex-M7 firmware image answers a Hello on its UART under QEMU.

  image_hello.py QEMU IMAGE SCHEMA_HASH_H

Starts qemu-system-arm -M mps2-an500 with the image's UART0 on a local TCP port, sends the
host's Hello (the frame of docs/link.md: COBS(Envelope || CRC-32 LE) || 0x00, the Envelope
encoded by hand), and checks the firmware's Hello: accepted, board "mps2-an500"."""
import os
import re
import socket
import struct
import subprocess
import sys
import time
import zlib

# The COBS code the project's other Python link scripts use.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from glove_circle import cobs_decode, cobs_encode  # noqa: E402


def varint(buf, i):
    v, shift = 0, 0
    while True:
        b = buf[i]
        i += 1
        v |= (b & 0x7F) << shift
        shift += 7
        if b < 0x80:
            return v, i


def fields(buf):
    """(field number, value) of a protobuf message: ints for varint and fixed32, bytes else."""
    i, out = 0, []
    while i < len(buf):
        key, i = varint(buf, i)
        number, kind = key >> 3, key & 7
        if kind == 0:
            v, i = varint(buf, i)
        elif kind == 5:
            v, i = struct.unpack_from("<I", buf, i)[0], i + 4
        elif kind == 1:
            v, i = struct.unpack_from("<Q", buf, i)[0], i + 8
        elif kind == 2:
            n, i = varint(buf, i)
            v, i = bytes(buf[i:i + n]), i + n
        else:
            raise ValueError("wire type %d" % kind)
        out.append((number, v))
    return out


def main():
    qemu, image, header = sys.argv[1:4]
    text = open(header).read()
    version = int(re.search(r"kProtocolVersion = (\d+)", text).group(1))
    schema = int(re.search(r"kSchemaHash = (0x[0-9a-fA-F]+)", text).group(1), 16)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    vm = subprocess.Popen([qemu, "-M", "mps2-an500", "-cpu", "cortex-m7", "-nographic", "-monitor", "none",
                           "-serial", "tcp:127.0.0.1:%d,server=on,wait=on" % port, "-kernel", image],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 20
        while True:
            try:
                link = socket.create_connection(("127.0.0.1", port), timeout=1)
                break
            except OSError:
                if time.time() > deadline:
                    print("image_hello: QEMU did not open its serial port")
                    return 1
                time.sleep(0.1)
        hello = bytes([0x08, version, 0x15]) + struct.pack("<I", schema)
        envelope = bytes([0x08, 1, 0x52, len(hello)]) + hello  # seq 1, field 10: hello
        link.sendall(b"\0" + cobs_encode(envelope + struct.pack("<I", zlib.crc32(envelope))) + b"\0")
        buf, deadline = b"", time.time() + 20
        link.settimeout(0.5)
        while time.time() < deadline:
            try:
                buf += link.recv(4096)
            except socket.timeout:
                pass
            *frames, buf = buf.split(b"\0")
            for f in frames:
                try:
                    p = cobs_decode(f)
                except ValueError:  # a broken frame: wait for the next
                    continue
                if len(p) < 5 or zlib.crc32(p[:-4]) != struct.unpack("<I", p[-4:])[0]:
                    continue
                for number, body in fields(p[:-4]):
                    if number != 10:
                        continue
                    answer = dict(fields(body))
                    board = answer.get(3, b"").decode()
                    accepted = answer.get(4, 0) == 1
                    print("firmware Hello: board %r, accepted %s, schema hash 0x%08x"
                          % (board, accepted, answer.get(2, 0)))
                    return 0 if accepted and board == "mps2-an500" else 1
        print("image_hello: no Hello from the firmware within 20 s")
        return 1
    finally:
        vm.kill()
        vm.wait()


if __name__ == "__main__":
    sys.exit(main())
