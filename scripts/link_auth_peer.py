#!/usr/bin/python3
"""A host for the authenticated firmware link, written from docs/link.md alone.

Connects to apprentice-firmware's link (tcp://HOST:PORT), sends a Hello with a fresh nonce
under the hello key, checks the firmware's Hello under the session key it implies, and asks
for the firmware's Status under that key. With --meddle it then sends one StatusRequest
twice (a replay) and two out of order (a reorder) before asking again, so the firmware's
counters show what it refused. Prints JSON: the firmware's answer and its link counters.

  apprentice-firmware --link tcp://127.0.0.1:7000 --key link.key &
  scripts/link_auth_peer.py --link tcp://127.0.0.1:7000 --key link.key [--meddle]

Exit status 0 when the firmware accepted the Hello, 2 when it refused (its reason is printed),
1 for anything else. Needs Debian's python3-protobuf and protoc.
"""
import argparse
import hashlib
import hmac
import json
import os
import socket
import subprocess
import sys
import tempfile
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from glove_circle import ROOT, cobs_decode, cobs_encode  # noqa: E402

HELLO_KEY_ID, SESSION_KEY_ID = 1, 2
TAG_SIZE = 16


def load_link_messages():
    out = tempfile.mkdtemp(prefix="apprentice-py-")
    subprocess.run(["protoc", "-I" + ROOT, "--python_out=" + out, "proto/link.proto"], check=True)
    open(os.path.join(out, "proto", "__init__.py"), "w").close()
    sys.path.insert(0, out)
    from proto import link_pb2
    return link_pb2


def read_key(path):
    text = "".join(open(path).read().split())
    key = bytes.fromhex(text)
    if not 16 <= len(key) <= 64:
        sys.exit(path + ": a link key has 16 to 64 bytes")
    return key


def schema_hash():
    """The first 32 bits of SHA-256 over proto/link.proto followed by proto/link.options."""
    text = b"".join(open(os.path.join(ROOT, "proto", f), "rb").read() for f in ("link.proto", "link.options"))
    return int.from_bytes(hashlib.sha256(text).digest()[:4], "big")


def mac(key, data):
    return hmac.new(key, data, hashlib.sha256).digest()


class AuthenticatedLink:
    def __init__(self, url, psk, pb):
        host, port = url[len("tcp://"):].rsplit(":", 1)
        self.sock = socket.create_connection((host, int(port)), timeout=10)
        self.sock.sendall(b"\0")  # ends whatever partial frame the firmware holds
        self.pb, self.psk, self.seq, self.rx = pb, psk, 0, b""
        self.hello_key = mac(psk, b"apprentice link hello v1")
        self.session_key = None
        self.nonce = os.urandom(16)

    def sealed(self, env, seq=None):
        self.seq += 1
        env.seq = self.seq if seq is None else seq
        body = env.SerializeToString()
        key_id = SESSION_KEY_ID if self.session_key else HELLO_KEY_ID
        key = self.session_key or self.hello_key
        tag = mac(key, b"H" + bytes([key_id]) + body)[:TAG_SIZE]
        payload = b"\0" + bytes([key_id]) + body + tag
        return cobs_encode(payload + zlib.crc32(payload).to_bytes(4, "little")) + b"\0"

    def send(self, env, seq=None):
        frame = self.sealed(env, seq)
        self.sock.sendall(frame)
        return frame

    def receive(self):
        """The next envelope the firmware sent, and whether it came authenticated."""
        while True:
            while b"\0" not in self.rx:
                chunk = self.sock.recv(65536)
                if not chunk:
                    sys.exit("the firmware closed the link")
                self.rx += chunk
            frame, self.rx = self.rx.split(b"\0", 1)
            if not frame:
                continue
            raw = cobs_decode(frame)
            payload, crc = raw[:-4], int.from_bytes(raw[-4:], "little")
            if len(raw) < 4 or zlib.crc32(payload) != crc:
                continue
            env = self.pb.Envelope()
            if payload[0] != 0:  # plain: only a refusal is taken
                env.ParseFromString(payload)
                if env.WhichOneof("body") == "hello" and not env.hello.accepted:
                    return env, False
                continue
            key_id, body, tag = payload[1], payload[2:-TAG_SIZE], payload[-TAG_SIZE:]
            if key_id != SESSION_KEY_ID:
                continue
            env.ParseFromString(body)
            key = self.session_key
            if env.WhichOneof("body") == "hello" and len(env.hello.nonce) == 16:
                key = mac(self.psk, b"apprentice link session v1" + self.nonce + env.hello.nonce)
            if key is None or not hmac.compare_digest(mac(key, b"F" + bytes([key_id]) + body)[:TAG_SIZE], tag):
                continue
            self.session_key = key
            return env, True

    def wait(self, body):
        while True:
            env, authenticated = self.receive()
            if env.WhichOneof("body") == body or (body == "hello" and not authenticated):
                return env


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--link", required=True, help="the firmware link, tcp://HOST:PORT")
    ap.add_argument("--key", required=True, help="the pre-shared key file (hex)")
    ap.add_argument("--meddle", action="store_true", help="also send a replayed and a reordered envelope")
    a = ap.parse_args()
    if not a.link.startswith("tcp://"):
        sys.exit("--link must be tcp://HOST:PORT")
    pb = load_link_messages()
    link = AuthenticatedLink(a.link, read_key(a.key), pb)
    hello = pb.Envelope()
    hello.hello.protocol_version = 1
    hello.hello.schema_hash = schema_hash()
    hello.hello.board = "python-peer"
    hello.hello.nonce = link.nonce
    link.send(hello)
    answer = link.wait("hello").hello
    if not answer.accepted:
        print(json.dumps({"accepted": False, "reason": answer.reason}))
        return 2
    request = pb.Envelope()
    request.status_request.SetInParent()
    if a.meddle:
        frame = link.send(request)
        link.wait("status")
        link.sock.sendall(frame)  # the same bytes again: a replay
        later = link.seq + 2
        link.send(request, seq=later)  # then an older seq after a newer one: a reorder
        link.send(request, seq=later - 1)
        link.seq = later
        link.wait("status")
    link.send(request)
    status = link.wait("status").status
    counters = {f.name: getattr(status.link, f.name) for f in status.link.DESCRIPTOR.fields}
    print(json.dumps({"accepted": True, "board": answer.board, "handshaken": status.handshaken, "link": counters}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
