#!/usr/bin/python3
"""Hostile DIS traffic for tests/net/dis_hostile_test.sh (its own struct-based encoder).

dis_hostile.py --to PORT --seconds S --out FILE [--period P] [--brief S2]

For S seconds, every P seconds (default 0.2), to 127.0.0.1:PORT:
 - an Entity State of 60:70:1 (exercise 9) whose marking bytes are 53 c4 4c ("S", an
   invalid UTF-8 lead byte, "L"), character set 1 (ASCII);
 - an Entity State of 60:70:2 located 1e308 m from the Earth's centre (finite, unphysical);
 - an Entity State of 60:70:3 whose header length says 120 of its 144 bytes (the 24-byte
   tail is no PDU);
 - a Stop/Freeze from 61:71 (not the configured simulation manager), to everybody;
 - for the first S2 seconds only (default 2), a plain Entity State of 60:70:4 "BRIEF"
   (it then times out in the receiver).
Every datagram sent is written to FILE as one hex line (for tshark).
"""
import argparse
import math
import socket
import struct
import time

A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)


def ecef(lat_deg, lon_deg, h):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    return ((n + h) * math.cos(lat) * math.cos(lon), (n + h) * math.cos(lat) * math.sin(lon),
            (n * (1 - E2) + h) * math.sin(lat))


def header(ptype, family, length, ts=0):
    return struct.pack('>BBBBIHBB', 7, 9, ptype, family, ts, length, 0, 0)


def entity_state(entity, t, marking, loc=None):
    if loc is None:
        loc = ecef(36.9, -75.0 + 0.01 * entity, -20.0)
    ts = (int(t / 3600.0 * 2 ** 31) & 0x7FFFFFFF) << 1
    body = struct.pack('>HHHBB', 60, 70, entity, 1, 0)
    body += struct.pack('>BBHBBBB', 1, 4, 225, 3, 0, 0, 0) * 2
    body += struct.pack('>fff', 0, 0, 0) + struct.pack('>ddd', *loc) + struct.pack('>fff', 0, 0, 0)
    body += struct.pack('>I', 0) + struct.pack('>B', 1) + bytes(15) + struct.pack('>ffffff', 0, 0, 0, 0, 0, 0)
    body += struct.pack('>B', 1) + marking.ljust(11, b'\0') + struct.pack('>I', 0)
    return header(1, 1, 12 + len(body), ts) + body


def stop_freeze(request_id):
    body = struct.pack('>HHH', 61, 71, 0) + struct.pack('>HHH', 0xFFFF, 0xFFFF, 0)
    body += struct.pack('>II', 0, 0) + struct.pack('>BBHI', 1, 0x00, 0, request_id)
    return header(14, 5, 12 + len(body)) + body


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--to', type=int, required=True)
    ap.add_argument('--seconds', type=float, required=True)
    ap.add_argument('--period', type=float, default=0.2)
    ap.add_argument('--out', required=True)
    ap.add_argument('--brief', type=float, default=2.0)
    a = ap.parse_args()
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    dest = ('127.0.0.1', a.to)
    t0 = time.monotonic()
    sent = []
    n = 0
    while time.monotonic() - t0 < a.seconds:
        t = time.monotonic() - t0
        short = bytearray(entity_state(3, t, b'SHORT'))
        short[8:10] = struct.pack('>H', 120)
        for d in (entity_state(1, t, b'\x53\xc4\x4c'), entity_state(2, t, b'FAR', (1e308, 0.0, 0.0)),
                  bytes(short), stop_freeze(700 + n)) + ((entity_state(4, t, b'BRIEF'),) if t < a.brief else ()):
            tx.sendto(d, dest)
            if n == 0:
                sent.append(d)
        n += 1
        time.sleep(a.period)
        if n == 1:
            write(a.out, sent)
    write(a.out, sent)


def write(path, sent):
    with open(path, 'w') as f:
        for d in sent:
            f.write(d.hex() + '\n')


if __name__ == '__main__':
    main()
