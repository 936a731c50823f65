#!/usr/bin/env python3
"""Emulated equipment for an avfed hardware proxy, written from docs/hardware-proxy.md alone.

Python 3.11 standard library only. Two devices, over UDP or a serial device, with --drop-every N:

* the test federates' damper (force = -c * velocity; input "oscillator" of
  avfed::test::OscillatorState, output "force" of avfed::test::Force);
* the memo's winds, models 1 and 2 (no wind; constant or a shear of up to four points,
  interpolated linearly in height), reading its config from the scenario: input "helicopter"
  (avfed::HelicopterOutput, previous instant), output "wind" (avfed::WindOutput). Model 3 draws
  avfed's random streams and is not emulated here.

    tools/hwemu.py --udp 127.0.0.1:47001 --damping 0.2
    tools/hwemu.py --serial /dev/ttyUSB1 --damping 0.2
    tools/hwemu.py --pty --damping 0.2      # prints "serial device: /dev/pts/N"
    tools/hwemu.py --udp 127.0.0.1:47002 --device winds --scenario S.toml --name winds
"""
import argparse
import math
import os
import select
import signal
import socket
import struct
import sys
import time
import tomllib
import zlib

MAGIC = b"AVHW"
VERSION = 1
HELLO, HELLO_ACK, INPUT, OUTPUT = 1, 2, 3, 4
HEADER = struct.Struct("<4sBBHIqII")  # magic, version, kind, topic, sequence, instant, length, crc
ENCAPSULATION = b"\x00\x01\x00\x00"  # plain CDR, little-endian


def encode(kind, topic, sequence, instant, body):
    head = struct.pack("<4sBBHIqI", MAGIC, VERSION, kind, topic, sequence, instant, len(body))
    crc = zlib.crc32(body, zlib.crc32(head)) & 0xFFFFFFFF
    return head + struct.pack("<I", crc) + body


def decode(data):
    """(kind, topic, sequence, instant, body) or None."""
    if len(data) < HEADER.size:
        return None
    magic, version, kind, topic, sequence, instant, length, crc = HEADER.unpack_from(data)
    if magic != MAGIC or version != VERSION or HEADER.size + length != len(data):
        return None
    body = data[HEADER.size:]
    if zlib.crc32(body, zlib.crc32(data[:24])) & 0xFFFFFFFF != crc:
        return None
    return kind, topic, sequence, instant, body


def parse_hello(body):
    seed, tick_num, tick_den, period = struct.unpack_from("<QqqQ", body, 0)
    at = 32
    name_len = body[at]
    name = body[at + 1:at + 1 + name_len].decode()
    at += 1 + name_len
    n_in, n_out = struct.unpack_from("<HH", body, at)
    at += 4
    ports = []
    for _ in range(n_in + n_out):
        (type_hash,) = struct.unpack_from("<Q", body, at)
        topic_len = body[at + 8]
        topic = body[at + 9:at + 9 + topic_len].decode()
        at += 9 + topic_len
        ports.append((type_hash, topic))
    return name, ports[:n_in], ports[n_in:]


class Damper:
    inputs = ["oscillator"]
    outputs = ["force"]

    def __init__(self, damping):
        self.c = damping

    def step(self, instant, bodies):
        # OscillatorState: Stamp (int64 instant, uint32 producer, uint32 seq), double position, velocity.
        _, _, _, _position, velocity = struct.unpack_from("<qIIdd", bodies[0], 4)
        newtons = -self.c * velocity
        return [ENCAPSULATION + struct.pack("<qIId", 0, 0, 0, newtons)]


class Winds:
    """avfed's winds federate, models 1 and 2, computed in the same order of operations (IEEE
    double arithmetic and the C library's sin/cos: the same bits as the C++ model)."""
    inputs = ["helicopter"]
    outputs = ["wind"]

    def __init__(self, scenario, name):
        with open(scenario, "rb") as f:
            doc = tomllib.load(f)
        spec = doc.get("federates", {}).get(name)
        if spec is None:
            sys.exit(f"hwemu.py: {scenario}: no federate named '{name}' in [federates]")
        config = spec.get("config", {})
        if spec.get("kind") == "hardware":  # the proxy's table: the device's config is `model`
            config = config.get("model", {})
        self.model = int(config.get("model", 1))
        if self.model not in (1, 2):
            sys.exit(f"hwemu.py: {scenario}: federates.{name}: wind model {self.model} is not emulated (1 or 2)")
        degree = math.pi / 180.0
        heights = [float(x) for x in config.get("shear_heights_m", [])]
        speeds = [float(x) for x in config.get("shear_speeds_mps", [])]
        directions = [float(x) * degree for x in config.get("shear_directions_deg", [])]
        self.points = list(zip(heights, speeds, directions))
        self.initial_altitude_down = float(config.get("initial_altitude_down_m", 0.0))

    def shear(self, height):
        p = self.points
        if not p:
            return 0.0, 0.0
        if height <= p[0][0]:
            return p[0][1], p[0][2]
        if height >= p[-1][0]:  # the top point holds above it
            return p[-1][1], p[-1][2]
        i = 0
        while height > p[i + 1][0]:
            i += 1
        f = (height - p[i][0]) / (p[i + 1][0] - p[i][0])
        return p[i][1] + f * (p[i + 1][1] - p[i][1]), p[i][2] + f * (p[i + 1][2] - p[i][2])

    def step(self, instant, bodies):
        # HelicopterOutput: encapsulation (4), Stamp (16), time_s, latitude, longitude, altitude_down.
        # No body: the first instant has no previous-instant sample.
        altitude_down = struct.unpack_from("<d", bodies[0], 4 + 16 + 24)[0] if bodies[0] else self.initial_altitude_down
        speed, direction = (0.0, 0.0) if self.model == 1 else self.shear(-altitude_down)
        # WindOutput: Stamp, wind_ned[3], horizontal speed, direction from north, vertical, model (long).
        # The wind blows from `direction`: the air moves the other way (0.0 - x keeps +0.0 for no wind).
        wind = (0.0 - speed * math.cos(direction), 0.0 - speed * math.sin(direction), 0.0)
        return [ENCAPSULATION + struct.pack("<qII6di", 0, 0, 0, *wind, speed, direction, 0.0, self.model)]


class UdpLink:
    def __init__(self, address):
        host, port = address.rsplit(":", 1)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind((host, int(port)))
        self.peer = None

    def messages(self):
        while True:
            data, self.peer = self.sock.recvfrom(65536)
            # One or more messages back to back; a length that does not fit ends the datagram.
            while data:
                (length,) = struct.unpack_from("<I", data, 20) if len(data) >= HEADER.size else (len(data),)
                size = HEADER.size + length if HEADER.size + length <= len(data) else len(data)
                yield data[:size]
                data = data[size:]

    def send(self, data):
        self.sock.sendto(data, self.peer)


class SerialLink:
    def __init__(self, path=None):
        import termios
        import tty
        if path is None:  # a new pseudo-terminal pair: serve its master side, the proxy opens the slave
            self.fd, self.slave = os.openpty()
            tty.setraw(self.slave)
            self.path = os.ttyname(self.slave)
        else:
            self.fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
            tty.setraw(self.fd)
            attrs = termios.tcgetattr(self.fd)
            attrs[4] = attrs[5] = termios.B115200
            termios.tcsetattr(self.fd, termios.TCSANOW, attrs)
            self.path = path
        self.buf = b""

    def messages(self):
        while True:
            start = self.buf.find(MAGIC)
            if start < 0:
                self.buf = self.buf[-3:]
            else:
                self.buf = self.buf[start:]
                if len(self.buf) >= HEADER.size:
                    (length,) = struct.unpack_from("<I", self.buf, 20)
                    if length > 60000:
                        self.buf = self.buf[1:]
                        continue
                    if len(self.buf) >= HEADER.size + length:
                        msg, self.buf = self.buf[:HEADER.size + length], self.buf[HEADER.size + length:]
                        yield msg
                        continue
            select.select([self.fd], [], [], 0.1)
            try:
                self.buf += os.read(self.fd, 4096)
            except OSError:  # no reader on the other side yet (EIO on a pty master)
                time.sleep(0.01)

    def send(self, data):
        os.write(self.fd, data)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    where = ap.add_mutually_exclusive_group(required=True)
    where.add_argument("--udp", help="listen on host:port")
    where.add_argument("--serial", help="serial device path")
    where.add_argument("--pty", action="store_true", help="create a pseudo-terminal pair and print its slave's path")
    ap.add_argument("--device", choices=["damper", "winds"], default="damper")
    ap.add_argument("--damping", type=float, default=0.1, help="damper: force per m/s")
    ap.add_argument("--scenario", help="winds: the scenario whose federate --name this device stands in for")
    ap.add_argument("--name", default="winds", help="winds: the federate's name in the scenario")
    ap.add_argument("--drop-every", type=int, default=0, help="no reply to every Nth frame")
    args = ap.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    link = UdpLink(args.udp) if args.udp else SerialLink(args.serial)
    if args.device == "winds":
        if not args.scenario:
            ap.error("--device winds needs --scenario")
        model = Winds(args.scenario, args.name)
    else:
        model = Damper(args.damping)
    if args.pty:
        print("serial device:", link.path, flush=True)
    print("hwemu.py:", args.device, "on", args.udp or link.path, flush=True)
    frame = {}
    counts = {"frames": 0, "dropped": 0}
    for data in link.messages():
        msg = decode(data)
        if msg is None:
            continue
        kind, topic, sequence, instant, body = msg
        if kind == HELLO:
            name, ins, outs = parse_hello(body)
            if [t for _, t in ins] != model.inputs or [t for _, t in outs] != model.outputs:
                print("hwemu.py: HELLO for ports", ins, outs, "that this", args.device, "does not have", flush=True)
                continue
            link.send(encode(HELLO_ACK, 0, 0, 0, body))  # our ports are the ones asked for: echo
            frame = {}
        elif kind == INPUT:
            frame[topic] = body
            if len(frame) < len(model.inputs):
                continue
            bodies = [frame[i] for i in range(len(model.inputs))]
            frame = {}
            counts["frames"] += 1
            if args.drop_every and (sequence + 1) % args.drop_every == 0:
                counts["dropped"] += 1
                continue
            for index, out in enumerate(model.step(instant, bodies)):
                link.send(encode(OUTPUT, index, sequence, instant, out))


if __name__ == "__main__":
    main()
