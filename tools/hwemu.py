#!/usr/bin/env python3
"""Emulated equipment for an avfed hardware proxy, written from docs/hardware-proxy.md alone.

Python 3.11 standard library only. Three devices, over UDP or a serial device, with --drop-every N:

* the test federates' damper (force = -c * velocity; input "oscillator" of
  avfed::test::OscillatorState, output "force" of avfed::test::Force);
* the memo's control computer (STABDER trim, sideslip feed-forward, the LQI gain interpolated in
  the schedule avfed-control-gains writes, stick limits, anti-windup): inputs guidance,
  imu_attitude, imu_rate_gyro, helicopter, pilot_sticks; output control_sticks;
* the memo's winds, models 1 and 2 (no wind; constant or a shear of up to four points,
  interpolated linearly in height), reading its config from the scenario: input "helicopter"
  (avfed::HelicopterOutput, previous instant), output "wind" (avfed::WindOutput). Model 3 draws
  avfed's random streams and is not emulated here.

    tools/hwemu.py --udp 127.0.0.1:47001 --damping 0.2
    tools/hwemu.py --serial /dev/ttyUSB1 --damping 0.2
    tools/hwemu.py --pty --damping 0.2      # prints "serial device: /dev/pts/N"
    tools/hwemu.py --udp 127.0.0.1:47002 --device winds --scenario S.toml --name winds
    avfed-control-gains --scenario S.toml --name control -o gains.toml
    tools/hwemu.py --udp 127.0.0.1:47003 --device control --gains gains.toml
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
    """(name, input ports, output ports, the frame's period in seconds)."""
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
    # TickBase::Seconds: the exact tick count times the numerator, as a double, over the denominator.
    return name, ports[:n_in], ports[n_in:], float(period * tick_num) / float(tick_den)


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


def fp_remainder_2pi(a):
    """std::remainder(a, 2 pi): IEEE remainder, exact in both languages."""
    return math.remainder(a, 2.0 * 3.14159265358979323846)


def full_piv_lu_solve(a, b):
    """x with a x = b for a 3 x 3 `a` (list of rows), or None when `a` is not invertible: Eigen
    3.4's FullPivLU (complete pivoting, first largest |pivot| in column-major order, rank
    threshold 3 eps |largest pivot|), its elimination and its two triangular solves, in their
    order of operations, so the quotient bits are the C++ control computer's."""
    n = 3
    lu = [row[:] for row in a]
    row_t, col_t = [0] * n, [0] * n
    max_pivot = 0.0
    for k in range(n):
        best, bi, bj = abs(lu[k][k]), k, k
        for j in range(k, n):  # Eigen's visitor: column-major, a later one only if strictly bigger
            for i in range(k, n):
                if (j, i) != (k, k) and abs(lu[i][j]) > best:
                    best, bi, bj = abs(lu[i][j]), i, j
        if best == 0.0:
            return None
        max_pivot = max(max_pivot, best)
        row_t[k], col_t[k] = bi, bj
        if bi != k:
            lu[k], lu[bi] = lu[bi], lu[k]
        if bj != k:
            for r in lu:
                r[k], r[bj] = r[bj], r[k]
        for i in range(k + 1, n):
            lu[i][k] = lu[i][k] / lu[k][k]
        for j in range(k + 1, n):
            for i in range(k + 1, n):
                lu[i][j] = lu[i][j] - lu[i][k] * lu[k][j]
    threshold = max_pivot * (2.220446049250313e-16 * 3.0)
    if not all(abs(lu[i][i]) > threshold for i in range(n)):
        return None
    c = list(b)
    for k in range(n):  # P b
        c[k], c[row_t[k]] = c[row_t[k]], c[k]
    for i in range(n):  # unit lower, column by column; a zero entry skips its column
        if c[i] != 0.0:
            for j in range(i + 1, n):
                c[j] = c[j] - c[i] * lu[j][i]
    for i in reversed(range(n)):  # upper, from the last row
        if c[i] != 0.0:
            c[i] = c[i] / lu[i][i]
            for j in range(i):
                c[j] = c[j] - c[i] * lu[j][i]
    for k in reversed(range(n)):  # Q c
        c[k], c[col_t[k]] = c[col_t[k]], c[k]
    return c


def bracket(grid, x):
    """(i, f): x clamped to the grid, in [grid[i], grid[i + 1]] at fraction f (the C++ models' loop)."""
    x = min(max(x, grid[0]), grid[-1])
    i = 0
    while i + 2 < len(grid) and x > grid[i + 1]:
        i += 1
    return i, (x - grid[i]) / (grid[i + 1] - grid[i])


class StabderTable:
    """The STABDER table's cubic fits (TOML written by avfed-stabder), evaluated like
    StabderTable::Evaluate: Horner in x = airspeed_kt / 100 on the two bracketing descent rates,
    then linear in descent rate."""

    def __init__(self, path):
        with open(path, "rb") as f:
            doc = tomllib.load(f)
        header = doc["header"]
        self.airspeeds_kt = [float(v) for v in header["airspeeds_kt"]]
        self.descent_rates = [float(v) for v in header["descent_rates_mps"]]
        self.fits = [[[float(c) for c in row] for row in doc["fit"][item]] for item in header["items"]]

    def evaluate(self, airspeed_mps, descent_rate_mps):
        """Items in the table's order: pitch, roll, 4 sticks, 3 air velocities, then X..N x u..dR."""
        v_kt = airspeed_mps * (3600.0 / 1852.0)
        v_kt = min(max(v_kt, self.airspeeds_kt[0]), self.airspeeds_kt[-1])
        j, f = bracket(self.descent_rates, descent_rate_mps)
        x = v_kt / 100.0
        values = []
        for rows in self.fits:
            c0, c1 = rows[j], rows[j + 1]
            y0 = c0[0] + x * (c0[1] + x * (c0[2] + x * c0[3]))
            y1 = c1[0] + x * (c1[1] + x * (c1[2] + x * c1[3]))
            values.append(y0 + f * (y1 - y0))
        return values


class Control:
    """The memo's control computer (avfed kind "control", velocity model): STABDER trim at the
    commanded operating point, the sideslip feed-forward, the LQI gain interpolated in the
    schedule that avfed-control-gains wrote, stick limits and the integrators' anti-windup, in the
    C++ model's order of operations (IEEE doubles, the C library's sin/cos/tan)."""
    inputs = ["guidance", "imu_attitude", "imu_rate_gyro", "helicopter", "pilot_sticks"]
    outputs = ["control_sticks"]
    GRAVITY = 9.80665
    KV, KP, KR, KPHI = 1, 3, 5, 6  # state indices u v w p q r phi theta psi

    def __init__(self, gains_file):
        try:
            with open(gains_file, "rb") as f:
                doc = tomllib.load(f)
            design, schedule = doc["design"], doc["schedule"]
            self.table = StabderTable(design["table"])
            self.coupled = bool(design["coupled"])
            self.ixx, _, self.izz, self.ixz = (float(v) for v in design["inertia_kgm2"])
            self.stick_limit = [float(v) for v in design["stick_limit_m"]]
            self.max_integral = float(design["max_integral_abs_m"])
            self.airspeeds = [float(v) for v in schedule["airspeeds_mps"]]
            self.descents = [float(v) for v in schedule["descent_rates_mps"]]
            self.gains = [[float(v) for v in k] for k in schedule["gains"]]
        except (OSError, tomllib.TOMLDecodeError, KeyError, TypeError, ValueError) as e:
            sys.exit(f"hwemu.py: {gains_file}: not a gain schedule of avfed-control-gains "
                     f"({type(e).__name__}: {e})")
        if len(self.gains) != len(self.airspeeds) * len(self.descents) or any(len(k) != 48 for k in self.gains):
            sys.exit(f"hwemu.py: {gains_file}: [schedule] gains needs one 48-number row per grid point")
        self.start(0.0)

    def start(self, dt):
        """A new run (HELLO): its frame period, integrators from zero."""
        self.dt = dt
        self.integral = [0.0, 0.0, 0.0]

    def scheduled_gain(self, airspeed, descent):
        i, fx = bracket(self.airspeeds, airspeed)
        j, fy = bracket(self.descents, descent)
        n = len(self.airspeeds)
        k00, k01 = self.gains[j * n + i], self.gains[j * n + i + 1]
        k10, k11 = self.gains[(j + 1) * n + i], self.gains[(j + 1) * n + i + 1]
        return [(1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * d)
                for a, b, c, d in zip(k00, k01, k10, k11)]

    def sideslip_trim(self, values, lateral_airspeed):
        """(dS, dR, phi) that hold the sideslip velocity steady: rows v p r of the design model."""
        deriv = values[9:]  # 6 x 10, row-major: X Y Z L M N x u v w p q r dB dC dS dR

        def d(row, col):
            if not self.coupled:
                longitudinal_row = row in (0, 2, 4)
                longitudinal_col = col in (0, 2, 4, 6, 7)
                if longitudinal_row != longitudinal_col:
                    return 0.0
            return deriv[row * 10 + col]

        i1 = self.ixx * self.izz / (self.ixx * self.izz - self.ixz * self.ixz)
        i2, i3 = i1 * self.ixz / self.izz, i1 * self.ixz / self.ixx

        def acc(row, col):  # the accelerations' rows of the design model (I1 I2 I3 mix L and N)
            if row == 3:
                return i1 * d(3, col) + i3 * d(5, col)
            if row == 5:
                return i2 * d(3, col) + i1 * d(5, col)
            return d(row, col)

        pitch, roll = values[0], values[1]
        a_phi = {self.KV: 0.0 + self.GRAVITY * math.cos(pitch) * math.cos(roll), self.KP: 0.0, self.KR: 0.0}
        a = [[acc(r, 8), acc(r, 9), a_phi[r]] for r in (self.KV, self.KP, self.KR)]
        b = [-acc(r, self.KV) * lateral_airspeed for r in (self.KV, self.KP, self.KR)]
        x = full_piv_lu_solve(a, b)
        return (0.0, 0.0, 0.0) if x is None else tuple(x)

    def step(self, instant, bodies):
        guidance, attitude, rates, truth, pilot = bodies
        if not guidance:
            raise ValueError("control: input 'guidance' has no sample at this instant")
        # GuidanceCommand: encapsulation (4), Stamp (16), then doubles (loop.idl order).
        g = struct.unpack_from("<20d", guidance, 20)
        velocity_error, bank_cmd, heading_cmd, turn_rate_cmd = g[10:13], g[4], g[5], g[6]
        airspeed, lateral_airspeed, descent_rate = g[18], g[19], -g[3]
        roll = pitch = yaw = 0.0
        p = q = r = 0.0
        h = struct.unpack_from("<28d", truth, 20) if truth else None  # HelicopterOutput up to yaw
        if attitude:
            pitch, roll, yaw = struct.unpack_from("<3d", attitude, 20)
        elif h:
            roll, pitch, yaw = h[25], h[26], h[27]
        if rates:
            p, q, r = struct.unpack_from("<3d", rates, 20)
        elif h:
            p, q, r = h[19], h[20], h[21]
        displacement, engaged = (0.0,) * 4, (False,) * 4
        if pilot:
            displacement = struct.unpack_from("<4d", pilot, 20)
            engaged = struct.unpack_from("<4?", pilot, 52)

        trim = self.table.evaluate(airspeed, descent_rate)
        ff_lateral, ff_directional, ff_roll = (0.0, 0.0, 0.0) if lateral_airspeed == 0.0 else \
            self.sideslip_trim(trim, lateral_airspeed)
        trim_stick = [trim[2], trim[3], trim[4] + ff_lateral, trim[5] + ff_directional]
        k = self.scheduled_gain(airspeed, descent_rate)
        cth = math.cos(pitch)
        z = [-velocity_error[0], -velocity_error[1], -velocity_error[2], p,
             q - turn_rate_cmd * math.sin(roll) * cth, r - turn_rate_cmd * math.cos(roll) * cth,
             fp_remainder_2pi(roll - (trim[1] + ff_roll + bank_cmd)), fp_remainder_2pi(pitch - trim[0]),
             fp_remainder_2pi(yaw - heading_cmd), *self.integral]
        sticks, hold = [], False
        for i in range(4):
            row = k[i * 12:(i + 1) * 12]
            d = -row[0] * z[0]  # Eigen's -K z for a 4 x 12 gain: each row summed in column order
            for j in range(1, 12):
                d = d + -row[j] * z[j]
            stick = trim_stick[i] + displacement[i] if engaged[i] else trim_stick[i] + d + displacement[i]
            limit = self.stick_limit[i]
            if abs(stick) > limit:
                stick = min(max(stick, -limit), limit)
                hold = True
            if engaged[i]:
                hold = True
            sticks.append(stick)
        if not hold:
            self.integral = [min(max(self.integral[i] + z[i] * self.dt, -self.max_integral), self.max_integral)
                             for i in range(3)]
        # StickCommand: Stamp, four sticks, valid.
        return [ENCAPSULATION + struct.pack("<qII4d?", 0, 0, 0, *sticks, True)]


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
    ap.add_argument("--device", choices=["damper", "winds", "control"], default="damper")
    ap.add_argument("--damping", type=float, default=0.1, help="damper: force per m/s")
    ap.add_argument("--scenario", help="winds: the scenario whose federate --name this device stands in for")
    ap.add_argument("--name", default="winds", help="winds: the federate's name in the scenario")
    ap.add_argument("--gains", help="control: the gain schedule file that avfed-control-gains wrote")
    ap.add_argument("--drop-every", type=int, default=0, help="no reply to every Nth frame")
    args = ap.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    link = UdpLink(args.udp) if args.udp else SerialLink(args.serial)
    if args.device == "control":
        if not args.gains:
            ap.error("--device control needs --gains (written by avfed-control-gains)")
        model = Control(args.gains)
    elif args.device == "winds":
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
            name, ins, outs, dt = parse_hello(body)
            if [t for _, t in ins] != model.inputs or [t for _, t in outs] != model.outputs:
                print("hwemu.py: HELLO for ports", ins, outs, "that this", args.device, "does not have", flush=True)
                continue
            if hasattr(model, "start"):
                model.start(dt)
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
