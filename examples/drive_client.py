#!/usr/bin/env python3
"""A simulator's side of `steercal drive`, with Python's standard library only.

It sends the driver's inputs as steercal's input packets (a steering sine, a little
throttle) to the loop's --input port, receives the state packets the loop sends to its --send
port, prints the state now and then, and checks the packets: magic, version, size, and
sequence numbers that go up by one from the first packet it sees. Exits 1 if any packet was missing, repeated, out of
order or malformed. The packet layouts are docs/realtime.md's.

    steercal drive --vehicle data/vehicles/reference.yaml \\
        --maneuver data/maneuvers/drive-80kph.yaml --duration 10 \\
        --input udp:127.0.0.1:9870 --send udp:127.0.0.1:9871 --send-rate 100 &
    python3 examples/drive_client.py --to 127.0.0.1:9870 --listen 127.0.0.1:9871
"""

import argparse
import math
import socket
import struct
import sys
import time

INPUT_MAGIC, INPUT_VERSION = 0x4E494353, 1
INPUT = struct.Struct("<IHBbQQddd")  # magic, version, steering kind, gear, sequence, time, 3 f64
OUTPUT_MAGIC, OUTPUT_VERSION = 0x54554F53, 1
OUTPUT_HEADER = struct.Struct("<IHHQ")  # magic, version, field count, sequence
GEAR_AUTOMATIC = 127
# The first fields of the state packet (docs/realtime.md, "The state packet").
FIELDS = ["time", "x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "roll_rate",
          "pitch_rate", "yaw_rate"]


def endpoint(text):
    host, _, port = text.rpartition(":")
    return host, int(port)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--to", type=endpoint, default=("127.0.0.1", 9870),
                        help="drive's --input udp address (default 127.0.0.1:9870)")
    parser.add_argument("--listen", type=endpoint, default=("127.0.0.1", 9871),
                        help="drive's --send udp address (default 127.0.0.1:9871)")
    parser.add_argument("--seconds", type=float, default=10.0,
                        help="how long to send; ends earlier when drive stops sending")
    parser.add_argument("--rate", type=float, default=100.0, help="input packets per second")
    parser.add_argument("--amplitude-deg", type=float, default=20.0)
    parser.add_argument("--frequency", type=float, default=0.5, help="the sine's, Hz")
    args = parser.parse_args()

    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    receiver.bind(args.listen)
    receiver.setblocking(False)

    start = time.monotonic()
    sent = received = problems = 0
    expected_sequence = None  # a client may join a run that has already begun
    last_state_time = start
    next_print = start
    while True:
        now = time.monotonic()
        t = now - start
        if t > args.seconds or (received and now - last_state_time > 1.0):
            break
        steering = math.radians(args.amplitude_deg) * math.sin(2 * math.pi * args.frequency * t)
        sender.sendto(INPUT.pack(INPUT_MAGIC, INPUT_VERSION, 0, GEAR_AUTOMATIC, sent,
                                 int(t * 1e9), steering, 0.1, 0.0), args.to)
        sent += 1
        while True:
            try:
                packet = receiver.recv(4096)
            except BlockingIOError:
                break
            last_state_time = time.monotonic()
            magic, version, count, sequence = OUTPUT_HEADER.unpack_from(packet)
            if (magic, version) != (OUTPUT_MAGIC, OUTPUT_VERSION) or \
                    len(packet) != OUTPUT_HEADER.size + 8 * count:
                print(f"malformed state packet: magic {magic:#x}, version {version}, "
                      f"{len(packet)} bytes", file=sys.stderr)
                problems += 1
                continue
            if expected_sequence is None:
                print(f"joined the run at state packet {sequence}")
            elif sequence != expected_sequence:
                print(f"sequence {sequence}, expected {expected_sequence}", file=sys.stderr)
                problems += 1
            expected_sequence = sequence + 1
            received += 1
            state = dict(zip(FIELDS, struct.unpack_from(f"<{len(FIELDS)}d", packet,
                                                         OUTPUT_HEADER.size)))
            if last_state_time >= next_print:
                next_print = last_state_time + 0.5
                print(f"t = {state['time']:7.3f} s  x = {state['x']:8.2f} m  "
                      f"y = {state['y']:7.2f} m  yaw = {state['yaw']:+.3f} rad  "
                      f"yaw rate = {state['yaw_rate']:+.3f} rad/s")
        time.sleep(max(0.0, start + sent / args.rate - time.monotonic()))
    print(f"sent {sent} input packets; received {received} state packets, "
          f"{problems} problem(s)")
    return 1 if problems or not received else 0


if __name__ == "__main__":
    sys.exit(main())
