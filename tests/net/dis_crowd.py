#!/usr/bin/python3
"""dis_crowd.py --to PORT --entities N --seconds S [--heartbeat H] [--exercise E]: a crowd of
N moving DIS entities (site 61, application 71, entity 1..N), each sending one Entity State
every H seconds, spread evenly (N/H PDUs a second, in 10 ms batches). They sit on a 100 x 100
grid 200 m apart near 36.9N 75W, each running east at 1..5 m/s (DRM 2, FPW), so every
receiver has N entities to dead-reckon every tick. Uses tests/net/dis_peer.py's encoder layout.
Prints the number of PDUs sent."""
import argparse
import math
import socket
import struct
import sys
import time
import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dis_peer as p  # noqa: E402


def es(exercise, entity, t, n_side):
    row, col = divmod(entity - 1, n_side)
    lat = 36.9 + row * 200.0 / 111320.0
    speed = 1.0 + (entity % 5)
    east = col * 200.0 + speed * t
    lon = -75.0 + east / (111320.0 * math.cos(math.radians(lat)))
    loc = p.ecef(lat, lon, 0.0)
    lat_r, lon_r = math.radians(lat), math.radians(lon)
    ve = (-math.sin(lon_r) * speed, math.cos(lon_r) * speed, 0.0)  # east unit vector in ECEF
    ts = (int((t % 3600.0) / 3600.0 * 2 ** 31) & 0x7FFFFFFF) << 1
    body = struct.pack('>HHHBB', 61, 71, entity, 2, 0)
    body += struct.pack('>BBHBBBB', 1, 3, 225, 1, 0, 0, 0) * 2
    body += struct.pack('>fff', *ve) + struct.pack('>ddd', *loc) + struct.pack('>fff', 0.3, 0, 0)
    body += struct.pack('>I', 0) + struct.pack('>B', 2) + bytes(15) + struct.pack('>ffffff', 0, 0, 0, 0, 0, 0)
    body += struct.pack('>B', 1) + ('CROWD%d' % entity).encode()[:11].ljust(11, b'\0') + struct.pack('>I', 0)
    return p.header(1, 1, 12 + len(body), exercise, ts) + body


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--to', type=int, required=True)
    ap.add_argument('--entities', type=int, default=10000)
    ap.add_argument('--seconds', type=float, required=True)
    ap.add_argument('--heartbeat', type=float, default=5.0)
    ap.add_argument('--exercise', type=int, default=9)
    a = ap.parse_args()
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 1 << 20)
    n_side = max(1, int(math.ceil(math.sqrt(a.entities))))
    start = time.monotonic()
    sent = 0
    while True:
        t = time.monotonic() - start
        if t >= a.seconds:
            break
        # Entities due by now: entity k sends at k/N*H, then every H.
        due = int(t / a.heartbeat * a.entities)
        while sent < due:
            k = sent % a.entities + 1
            try:
                s.sendto(es(a.exercise, k, time.monotonic() - start, n_side), ('127.0.0.1', a.to))
            except OSError:
                pass
            sent += 1
        time.sleep(0.01)
    print(sent)


if __name__ == '__main__':
    main()
