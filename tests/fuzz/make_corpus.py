#!/usr/bin/python3
"""Writes the seed corpora of the libFuzzer targets (tools/fuzz/) into tests/fuzz/corpus/.

Binary seeds are built here from the formats the targets document (can_console,
dds_control, cannelloni, key_file); text seeds are the shipped files (keel.toml, demo.toml, vehicles, scenarios, crew.toml, sonar.toml,
the legacy .H files, the DIS vectors); the input_log seed is a short recorded batch run
(needs build/bin/keel). Run from the repository root: /usr/bin/python3 tests/fuzz/make_corpus.py
Regression inputs (crashes found and fixed) live beside the seeds as regress-*; this script
never touches them.
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus")


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def copy(target, src, name=None, prefix=b""):
    with open(os.path.join(ROOT, src), "rb") as f:
        put(target, name or os.path.basename(src), prefix + f.read())


# can_console: records (tools/fuzz/can_console.cc). Message indices: 0 RoleRequest,
# 1 Heartbeat, 2 HelmSurfaces, 3 HelmThrottle, 4 JoystickAxes, 5 OodOrders, 6 OodBallast,
# 7 OodPeriscope, 8 WeaponsTorpedo, 9 WeaponsMissile, 10 OodTma.
DLC = {0: 8, 1: 8, 2: 8, 3: 8, 4: 8, 5: 8, 6: 8, 7: 8, 8: 8, 9: 8, 10: 8}


def signed(msg, station, payload, ticks=1, step=1):
    return bytes([0x80 | ticks, msg, station, step]) + payload


def raw(wire, ticks=1):
    return bytes([ticks, len(wire)]) + wire


def can_wire(can_id, data, flags=0):
    return struct.pack("<IBBH", can_id, len(data), flags, 0) + data


def can_console():
    hb = signed(1, 1, bytes([1, 0, 0, 0, 0, 0, 0, 0]))
    claim_helm = signed(0, 1, bytes([0, 1, 0, 0, 0, 0, 0, 0]))
    put("can_console", "heartbeat", hb * 3)
    put("can_console", "claim-and-steer", hb + claim_helm + b"".join(
        signed(m, 1, bytes([10 * k, 20, 30, 40, 0, 0, 0, 0])) for k in range(3) for m in (2, 3)))
    put("can_console", "every-message", b"".join(signed(m, 1 + m % 3, bytes(8)) for m in range(11)))
    put("can_console", "unsigned-and-raw", raw(can_wire(0x121, bytes(8))) + raw(can_wire(0x7FF, bytes(3))) +
        raw(can_wire(0x040, bytes([0, 0x10, 0, 0, 0, 0, 0, 0]), flags=0x04)) + raw(b"\x01\x02"))
    put("can_console", "error-frames", b"".join(
        raw(can_wire(cls, bytes([0, st, 0, 0, 0, 0, 5, 9]), flags=0x04)) for cls, st in
        ((0x004, 0x04), (0x004, 0x10), (0x040, 0), (0x004, 0x40), (0x100, 0))))


# dds_control: records (tools/fuzz/dds_control.cc): op, version, type, station, role,
# u64 counter, u16 payload_size, payload, u8 mac_size, mac.
def dds(op, typ, station, role, counter, payload, mac=bytes(16), version=1):
    return (bytes([op, version, typ, station, role]) + struct.pack("<QH", counter, len(payload)) + payload +
            bytes([len(mac)]) + mac)


def dds_control():
    hb = dds(0x81, 4, 1, 0xFF, 1, bytes([0]))
    claim = dds(0x81, 2, 1, 0xFF, 2, bytes([1, 1]))
    ctl = dds(0x81, 1, 1, 1, 3, bytes([2, 0]) + struct.pack("<d", 10.0) + bytes([1]) + struct.pack("<d", 120.0))
    put("dds_control", "heartbeat-claim-control", hb + claim + ctl)
    put("dds_control", "assign-release", dds(0x81, 2, 2, 0xFF, 5, bytes([1, 4])) + dds(0x81, 5, 2, 0xFF, 6, bytes([1, 4, 3])) +
        dds(0x81, 3, 2, 0xFF, 7, bytes([1, 4])))
    put("dds_control", "unsigned-bad", dds(0x01, 1, 1, 1, 1, bytes([1, 0]) + bytes(8)) +
        dds(0x01, 9, 1, 1, 1, bytes(3)) + dds(0x01, 1, 0, 0, 0, bytes(240), mac=bytes(32)))


# cannelloni: datagrams (hal/can/cannelloni_port.hpp).
def cannelloni():
    def frame(can_id, data, fd_flags=None):
        if fd_flags is None:
            return struct.pack(">IB", can_id, len(data)) + data
        return struct.pack(">IBB", can_id, len(data) | 0x80, fd_flags) + data

    def dgram(seq, frames):
        return struct.pack(">BBBH", 2, 0, seq, len(frames)) + b"".join(frames)

    put("cannelloni", "classic", dgram(1, [frame(0x121, bytes(range(8))), frame(0x80000123, bytes(4)),
                                           frame(0x40000100, b"")]))
    put("cannelloni", "fd", dgram(7, [frame(0x200, bytes(64), 1), frame(0x201, bytes(12), 3)]))
    put("cannelloni", "error", dgram(255, [frame(0x20000004, bytes([0, 0x10, 0, 0, 0, 0, 0, 0]))]))
    put("cannelloni", "truncated", dgram(3, [frame(0x121, bytes(8))])[:-3])


def text_seeds():
    for d, target in (("config/vehicles", "vehicle"), ("config/scenarios", "scenario")):
        for n in sorted(os.listdir(os.path.join(ROOT, d))):
            if n.endswith(".toml"):
                copy(target, os.path.join(d, n))
    copy("crew", "config/crew.toml")
    copy("sensors", "config/sensors/sonar.toml")
    for n in ("keel.toml", "demo.toml"):
        copy("run_config", os.path.join("config", n))
    # mission: u8 kind (0 mission, 1 torpedo, 2 Harpoon, 3 Tomahawk), then the file
    for kind, d in ((0, "config/missions"), (1, "config/weapons/heavyweight-torpedo.toml"),
                    (2, "config/weapons/harpoon.toml"), (3, "config/weapons/tomahawk.toml")):
        paths = ([os.path.join(d, n) for n in sorted(os.listdir(os.path.join(ROOT, d))) if n.endswith(".toml")]
                 if kind == 0 else [d])
        for src in paths:
            copy("mission", src, prefix=bytes([kind]))
    for h in ("SSNmodel.H", "SUBOFFmodel.H"):
        src = os.path.join("tests", "dynamics", "data", h)
        if os.path.exists(os.path.join(ROOT, src)):
            copy("uuvmodel", src, "british-" + h, b"\x00")
            copy("uuvmodel", src, "si-" + h, b"\x01")
    vec = os.path.join(ROOT, "tests", "net", "vectors")
    for n in sorted(os.listdir(vec)):
        if n.endswith(".raw"):
            copy("dis", os.path.join("tests", "net", "vectors", n))


# key_file: crew key files (config/key_file.hpp). The keys here are fixed test patterns,
# public and for fuzzing only: never a real station's key.
def key_file():
    def station(sid, key, name=None):
        out = "\n[[station]]\nid = %d\n" % sid
        if name is not None:
            out += 'name = "%s"\n' % name
        return out + 'key = "%s"\n' % key
    head = '# Keel crew keys (fuzz seed)\nformat = "keel-crew-keys-1"\n'
    k = ["%02x" % ((17 * s + 3 * i + 1) & 0xFF) for s in range(40) for i in range(16)]
    keys = ["".join(k[16 * s:16 * s + 16]) for s in range(40)]
    put("key_file", "one-station.toml", (head + station(1, keys[0], "helm-console")).encode())
    put("key_file", "three-stations.toml", (head + station(1, keys[1], "helm-console") + station(2, keys[2], "ood-console") +
                                            station(253, keys[3], "weapons-panel")).encode())
    put("key_file", "no-name.toml", (head + station(9, keys[4])).encode())
    put("key_file", "full.toml", (head + "".join(station(s + 1, keys[s], "station-%d" % (s + 1)) for s in range(32))).encode())
    put("key_file", "refused-weak-and-duplicate.toml", (head + station(1, "00" * 16) + station(2, keys[5]) +
                                                        station(2, keys[5]) + station(3, "0123")).encode())
    put("key_file", "refused-empty.toml", head.encode())
    put("key_file", "refused-format.toml", ('format = "keel-crew-keys-2"\n' + station(0, keys[6], "x") +
                                            'extra = 1\n').encode())
    put("key_file", "inline-and-escapes.toml", (head + '[[station]]\nid = 0x0c\nname = "a\\u00e9\\t"\nkey = \'%s\'\n'
                                                % keys[7].upper()).encode())


def input_log():
    keel = os.environ.get("KEEL_BIN", os.path.join(ROOT, "build", "bin")) + "/keel"
    if not os.access(keel, os.X_OK):
        print("make_corpus: no %s: input_log seeds not written" % keel, file=sys.stderr)
        return
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in (("batch-turn", ["--scenario", "config/scenarios/turning-circle-20deg-150rpm.toml"]),
                           ("batch-blow", ["--scenario", "config/scenarios/emergency-blow-50m.toml"])):
            if os.path.exists(os.path.join(OUT, "input_log", name + ".log")):
                continue  # kept: a recorded log is a seed as it is
            log = os.path.join(tmp, name + ".log")
            subprocess.run([keel, "batch", *args, "--duration", "1", "--log", log], cwd=ROOT, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            shutil.copy(log, os.path.join(OUT, "input_log", name + ".log"))


def dictionaries():
    """tests/fuzz/<target>.dict: the keys, section names and units of the text seeds, so
    the fuzzer writes keys the loaders know (libFuzzer -dict)."""
    import re
    common = ['"="', '"["', '"]"', '"[["', '"]]"', '"{"', '"}"', '","', '"\\""', '"\\x0a"', '"true"', '"false"',
              '"nan"', '"inf"', '"-inf"', '"1e308"', '"-0.0"', '"0x7fffffffffffffff"', '"#"']
    for target, pattern in (("vehicle", r"^\s*\[*([A-Za-z_][\w.]*)\]*\s*=?|\b(unit|value|source)\b|\"([a-zA-Z/^0-9*_-]{1,12})\""),
                            ("scenario", r"^\s*\[*([A-Za-z_][\w.]*)\]*\s*=?"),
                            ("crew", r"^\s*\[*([A-Za-z_][\w.]*)\]*\s*=?"),
                            ("run_config", r"^\s*#?\s*\[*([A-Za-z_][\w.]*)\]*\s*=?|\"([a-zA-Z/^0-9*._:-]{1,24})\""),
                            ("sensors", r"^\s*\[*([A-Za-z_][\w.]*)\]*\s*=?|\b(unit|value|source)\b|\"([a-zA-Z/^0-9*._-]{1,12})\""),
                            ("key_file", r"^\s*\[*([A-Za-z_][\w.]*)\]*\s*=?|\"(keel-crew-keys-1)\""),
                            ("mission", r"^\s*\[*([A-Za-z_][\w.]*)\]*\s*=?|\"([a-zA-Z/^0-9*_-]{1,12})\""),
                            ("uuvmodel", r"\b([A-Za-z_]\w*)\b")):
        words = set()
        d = os.path.join(OUT, target)
        for n in sorted(os.listdir(d)):
            if n.startswith("regress-"):
                continue  # crash inputs are no vocabulary
            with open(os.path.join(d, n), "rb") as f:
                for line in f.read().decode("latin-1").splitlines():
                    for m in re.finditer(pattern, line):
                        for g in m.groups():
                            if g and len(g) <= 40 and all(32 <= ord(ch) < 127 for ch in g):
                                words.add(g)
        if target == "uuvmodel":
            common_t = ['"#define"', '"#ifdef"', '"#ifndef"', '"#else"', '"#endif"', '"#undef"', '"const double"',
                        '"const int"', '"double"', '"["', '"]"', '"{"', '"}"', '";"', '"("', '")"', '"*"', '"/"']
        else:
            common_t = common
        with open(os.path.join(ROOT, "tests", "fuzz", target + ".dict"), "w") as f:
            f.write("# Generated by tests/fuzz/make_corpus.py from the %s seeds.\n" % target)
            for w in common_t:
                f.write(w + "\n")
            for w in sorted(words):
                f.write('"%s"\n' % w.replace("\\", "\\\\").replace('"', '\\"'))


if __name__ == "__main__":
    os.makedirs(os.path.join(OUT, "input_log"), exist_ok=True)
    can_console()
    dds_control()
    cannelloni()
    key_file()
    text_seeds()
    input_log()
    dictionaries()
