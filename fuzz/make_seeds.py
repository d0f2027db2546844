#!/usr/bin/env python3
"""Writes the named seeds of the fuzz corpus, fuzz/corpus/<target>/seed/.

Real inputs: the committed files of each kind (studies/, config/, results/),
plus a hardware file, a sensor log and a command log made by the built
programs of BUILD (`hoptune export`, `hoptune simulate --sensor-log`,
`hoptune-controller --replay`) and frames encoded from that log as
docs/robot_protocol.md specifies them. Hand-made inputs: malformed variants
of a real file of each kind (duplicate keys, several documents, quoted and
hexadecimal numbers, NaN, huge numbers, deep nesting, aliases, non-string
keys, tabs, a BOM, invalid UTF-8, truncation, ...).

Usage: python3 fuzz/make_seeds.py [BUILD]   (BUILD defaults to ./build)
Rewrites every seed/ folder; tools/fuzz.sh never removes these files.
"""
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")
# The revision recorded in the exported hardware file; any fixed string will
# do, it only keeps the seed the same from run to run.
REVISION = "b075a758aa42fdec00c5ceeb8b2d5ad382b43e6a"


def read(rel):
    with open(os.path.join(ROOT, rel), "rb") as f:
        return f.read()


class Seeds:
    def __init__(self, target):
        self.dir = os.path.join(CORPUS, target, "seed")
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)

    def add(self, name, data):
        if isinstance(data, str):
            data = data.encode()
        with open(os.path.join(self.dir, name), "wb") as f:
            f.write(data)


def first_number_span(text):
    """The span of the first plain number value `key: <number>` of text."""
    m = re.search(rb"^[ \t]*[A-Za-z_][A-Za-z0-9_]*:[ \t]+(-?[0-9][0-9.e+-]*)", text, re.M)
    return m.span(1) if m else None


def with_number(text, value):
    span = first_number_span(text)
    if not span:
        return text + b"\nx: " + value + b"\n"
    return text[: span[0]] + value + text[span[1]:]


def first_key_line(text):
    for line in text.splitlines(keepends=True):
        if re.match(rb"^[A-Za-z_]", line):
            return line
    return b"a: 1\n"


def yaml_malformed(seeds, base):
    """Malformed variants of the YAML file `base` (bytes)."""
    add = seeds.add
    add("dup-key-top", base + b"\n" + first_key_line(base))
    add("multi-doc", base + b"\n---\n" + base)
    add("doc-end-then-more", base + b"\n...\n" + first_key_line(base))
    for name, value in [
        ("quoted", b'"0.5"'), ("single-quoted", b"'0.5'"), ("hex", b"0x10"),
        ("octal", b"0o17"), ("plus-minus", b"+-0.1"), ("comma", b"1,5"),
        ("underscore", b"1_000"), ("nan", b".nan"), ("nan-word", b"NaN"),
        ("inf", b".inf"), ("minus-inf", b"-.inf"), ("huge", b"1e309"),
        ("huge-neg", b"-1e400"), ("tiny", b"4.9e-324"), ("long-int", b"123456789012345678901234567890"),
        ("bool", b"true"), ("null", b"~"), ("empty-value", b""), ("tag-str", b"!!str 1"),
        ("tag-float", b"!!float 1"), ("custom-tag", b"!robot 1"), ("list", b"[1, 2]"),
        ("map", b"{a: 1}"), ("minus-zero", b"-0"), ("trailing-dot", b"5."), ("leading-dot", b".5"),
        ("exp-only", b"1e"), ("int-max", b"2147483648"), ("int-min", b"-9223372036854775809"),
        ("uint64-over", b"18446744073709551616"), ("alias-undefined", b"*nope"),
    ]:
        add("number-" + name, with_number(base, value))
    # Deeper than yaml-cpp's own nesting guard (depth 2000 in 0.7), and
    # small enough to stay below -max_len (tools/fuzz.sh).
    depth = 3000
    add("deep-flow-seq", b"a: " + b"[" * depth + b"]" * depth + b"\n")
    add("deep-flow-map", b"a: " + b"{a: " * 2500 + b"1" + b"}" * 2500 + b"\n")
    add("deep-block", b"".join(b" " * i + b"k:\n" for i in range(150)) + b" " * 150 + b"v: 1\n")
    add("deep-unclosed", b"a: " + b"[" * depth + b"\n")
    add("self-alias", b"a: &a [*a]\n")
    add("alias-key", b"&a k: 1\n*a : 2\n")
    add("merge-key", b"base: &b {x: 1}\nother:\n  <<: *b\n  y: 2\n")
    add("laughs", b"a: &a [x, x, x, x, x, x, x, x, x]\n"
        + b"".join(b"%c: &%c [%s]\n" % (98 + i, 98 + i, b", ".join([b"*" + bytes([97 + i])] * 9))
                   for i in range(8)))
    add("alias-value", b"anchor: &v 1\n" + with_number(base, b"*v"))
    add("complex-key", b"? [1, 2]\n: 3\n" + base)
    add("int-key", b"1: 2\n" + base)
    add("map-key", b"{a: 1}: 2\n" + base)
    add("null-key", b"~: 1\n" + base)
    add("empty-key", b'"": 1\n' + base)
    add("tabs", re.sub(rb"^( +)", lambda m: b"\t" * (len(m.group(1)) // 2 or 1), base, flags=re.M))
    add("tab-after-colon", base.replace(b": ", b":\t", 5))
    add("bom", b"\xef\xbb\xbf" + base)
    add("bom-utf16", b"\xff\xfe" + base)
    add("crlf", base.replace(b"\n", b"\r\n"))
    add("cr-only", base.replace(b"\n", b"\r"))
    add("utf8-invalid-comment", b"# \xff\xfe\xc0\xaf\n" + base)
    add("utf8-invalid-value", with_number(base, b"\xff\xfe"))
    add("utf8-overlong-key", b"\xc0\xaf: 1\n" + base)
    add("nul-inside", base[: len(base) // 2] + b"\x00" + base[len(base) // 2:])
    for frac in (2, 3, 7):
        add("truncated-1of%d" % frac, base[: len(base) // frac])
    add("truncated-mid-line", base[: base.find(b":", len(base) // 2) + 1])
    add("one-byte", base[:1])
    add("empty", b"")
    add("only-comment", b"# nothing here\n")
    add("only-doc-marker", b"---\n")
    add("null-doc", b"~\n")
    add("scalar-doc", b"hello\n")
    add("seq-doc", b"- a\n- b\n")
    add("flow-seq-doc", b"[1, 2, 3]\n")
    add("unknown-key", base + b"\nno_such_key_at_all: 1\n")
    add("long-key", base + b"\n" + b"k" * 5000 + b": 1\n")
    add("unterminated-quote", base + b'\nx: "abc\n')
    add("directive", b"%YAML 1.2\n---\n" + base)
    add("bad-directive", b"%YAML 9.9\n---\n" + base)


def hardware_text(params, out):
    subprocess.run([os.path.join(BUILD, "apps", "hoptune"), "export", "--params", params,
                    "--git-revision", REVISION, "--out", out], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)
    with open(out, "rb") as f:
        return f.read()


def csv_malformed(seeds, header, rows):
    """Malformed variants of a CSV log with `header` and data `rows` (bytes lines)."""
    add = seeds.add
    good = header + b"".join(rows[:4])
    add("header-only", header)
    add("no-header", b"".join(rows[:4]))
    add("no-final-newline", good.rstrip(b"\n"))
    add("crlf", good.replace(b"\n", b"\r\n"))
    add("bom", b"\xef\xbb\xbf" + good)
    add("blank-lines", header + b"\n" + rows[0] + b"\n\n" + rows[1])
    add("comments-only", b"# a\n# b\n")
    add("comment-between", header + rows[0] + b"# note\n" + rows[1])
    add("empty", b"")
    add("nul", good[:-5] + b"\x00" + good[-5:])
    add("utf8-invalid", header + rows[0].replace(b",", b",\xff", 1))
    add("truncated-line", header + rows[0] + rows[1][: len(rows[1]) // 2])
    add("extra-column", header + rows[0].rstrip(b"\n") + b",1\n")
    add("missing-column", header + rows[0].rsplit(b",", 1)[0] + b"\n")
    add("empty-field", header + re.sub(rb",[^,]*,", b",,", rows[0], count=1))
    add("long-line", header + rows[0].rstrip(b"\n") + b"1" * 5000 + b"\n")
    add("header-dup", header + header + rows[0])
    add("header-reordered", b",".join(reversed(header.rstrip(b"\n").split(b","))) + b"\n" + rows[0])
    fields = rows[0].rstrip(b"\n").split(b",")
    for i in range(len(fields)):
        for name, value in [("nan", b"nan"), ("inf", b"inf"), ("huge", b"1e999"), ("hex", b"0x10"),
                            ("plusminus", b"+-1"), ("space", b" 1"), ("neg", b"-1"),
                            ("over", b"18446744073709551616"), ("frac", b"1.5"), ("word", b"ok")]:
            if name in ("nan", "huge", "hex", "over", "word") or i == 0:
                f = list(fields)
                f[i] = value
                add("field%d-%s" % (i, name), header + b",".join(f) + b"\n")
    add("seq-backwards", header + rows[1] + rows[0])
    add("seq-repeat", header + rows[0] + rows[0])


def sensor_frames(rows):
    """Sensor frames (docs/robot_protocol.md) of sensor-log rows."""
    frames = []
    for line in rows:
        f = line.rstrip(b"\n").split(b",")
        seq = int(f[0])
        t, x, z, phi, q1, q2, q3 = (float(v) for v in f[1:8])
        body = struct.pack("<4sHHQ7d", b"HTSF", 1, int(f[8]), seq, t, x, z, phi, q1, q2, q3)
        frames.append(body + struct.pack("<I", zlib.crc32(body)))
    return frames


STATUS = {b"ok": 0, b"held": 1, b"safe": 2}
PHASE = {b"HOLD": 0, b"PITCH": 1, b"EXTEND": 2, b"POSE": 3, b"SWING": 4, b"FALLEN": 5}  # fsm_controller.h
EVENT = {b"none": 0, b"fall": 9}  # safety_monitor.h SafetyEvent


def command_frames(rows):
    frames = []
    for line in rows:
        f = line.rstrip(b"\n").split(b",")
        event = EVENT[f[4]]
        body = struct.pack("<4sHBBQdddB3x", b"HTCF", 1, STATUS[f[2]], PHASE[f[3]],
                           int(f[0]), float(f[1]), float(f[5]), float(f[6]), event)
        frames.append(body + struct.pack("<I", zlib.crc32(body)))
    return frames


def frame_malformed(seeds, sensor, command):
    add = seeds.add
    for name, frame in (("sensor", sensor), ("command", command)):
        add(name + "-bad-magic", b"XXXX" + frame[4:])
        add(name + "-bad-version", frame[:4] + b"\x02\x00" + frame[6:])
        add(name + "-bad-crc", frame[:-1] + bytes([frame[-1] ^ 1]))
        add(name + "-short", frame[:-1])
        add(name + "-long", frame + b"\x00")
        add(name + "-header-only", frame[:8])
        body = bytearray(frame[:-4])
        body[6] = 0xFF  # sensor: reserved flags; command: unknown status
        add(name + "-byte6-ff", bytes(body) + struct.pack("<I", zlib.crc32(bytes(body))))
        body = bytearray(frame[:-4])
        body[24:32] = struct.pack("<d", float("nan"))
        add(name + "-nan", bytes(body) + struct.pack("<I", zlib.crc32(bytes(body))))
        body[24:32] = b"\x01\x00\x00\x00\x00\x00\xf0\x7f"  # signalling NaN
        add(name + "-snan", bytes(body) + struct.pack("<I", zlib.crc32(bytes(body))))
    body = bytearray(command[:-4])
    body[41] = 1  # reserved byte
    add("command-reserved", bytes(body) + struct.pack("<I", zlib.crc32(bytes(body))))
    body = bytearray(command[:-4])
    body[7] = 200  # phase out of range
    add("command-phase-200", bytes(body) + struct.pack("<I", zlib.crc32(bytes(body))))
    add("empty", b"")
    add("zeros-76", b"\x00" * 76)
    add("zeros-48", b"\x00" * 48)
    add("ff-76", b"\xff" * 76)


def json_malformed(seeds, base):
    add = seeds.add
    add("truncated-half", base[: len(base) // 2])
    add("truncated-1", base[:1])
    add("empty", b"")
    add("trailing-garbage", base + b"xyz")
    add("two-docs", base + base)
    add("bom", b"\xef\xbb\xbf" + base)
    add("deep-array", b"[" * 4000 + b"]" * 4000)
    add("deep-object", b'{"a":' * 1500 + b"1" + b"}" * 1500)
    add("deep-unclosed", b"[" * 8000)
    add("nan-literal", base.replace(b'"z": ', b'"z": NaN, "zz": ', 1))
    add("huge-number", re.sub(rb'("z": )[-0-9.e]+', rb"\g<1>1e400", base, count=1))
    add("big-int", re.sub(rb'("z": )[-0-9.e]+', rb"\g<1>123456789012345678901234567890", base, count=1))
    add("string-number", re.sub(rb'("z": )([-0-9.e]+)', rb'\1"\2"', base, count=1))
    add("q-array", re.sub(rb'"q": \{', b'"q": [1, 2], "qq": {', base, count=1))
    add("dup-key", base.replace(b"{", b'{"format": "x", ', 1))
    add("utf8-invalid", base.replace(b"hoptune-state-1", b"hoptune-\xff\xfe-1"))
    add("escaped-nul", base.replace(b"hoptune-state-1", b"hoptune\\u0000-state-1"))
    add("lone-surrogate", base.replace(b"hoptune-state-1", b"\\ud800"))
    add("controller-null", re.sub(rb'"controller": \{', b'"controller": null, "c0": {', base, count=1))
    add("controller-array", re.sub(rb'"controller": \{', b'"controller": [], "c0": {', base, count=1))
    add("phase-unknown", re.sub(rb'("phase": )"[A-Z]+"', rb'\1"JUMP"', base, count=1))
    add("phase-number", re.sub(rb'("phase": )"[A-Z]+"', rb"\g<1>3", base, count=1))
    add("time-huge", re.sub(rb'("last_sample_time": )[-0-9.e]+', rb"\g<1>1e308", base, count=1))
    add("top-array", b"[1, 2, 3]")
    add("top-number", b"1")
    add("top-string", b'"hoptune-state-1"')
    add("empty-object", b"{}")
    add("format-only", b'{"format": "hoptune-state-1"}')
    add("comment", b"// c\n" + base)


def main():
    tmp = tempfile.mkdtemp(prefix="hoptune-seeds-")
    try:
        make(tmp)
    finally:
        shutil.rmtree(tmp)


def make(tmp):
    yaml_kinds = {
        "model_params": (["studies/models/kenken.yaml"], "studies/models/kenken.yaml"),
        "fsm_params": (["studies/fsm_baseline.yaml", "studies/tuning/starts/library_2_25.yaml",
                        "studies/tuning/starts/period_one_1ms.yaml", "studies/tuning/starts/smooth_stance.yaml",
                        "studies/section5/candidate_1mps.yaml", "studies/section5/candidate_one_set.yaml",
                        "studies/section5/candidate_vertical.yaml", "results/fast_gait/best_params.yaml"],
                       "studies/fsm_baseline.yaml"),
        "scenario": ([os.path.join("studies/characteristic", f)
                      for f in sorted(os.listdir(os.path.join(ROOT, "studies/characteristic")))],
                     "studies/characteristic/stance_hip_extend.yaml"),
        "study": ([os.path.join(d, f) for d in ("studies/tuning", "studies/tuning/algorithms")
                   for f in sorted(os.listdir(os.path.join(ROOT, d))) if f.endswith(".yaml")],
                  "studies/tuning/quick_1ms.yaml"),
        "robot_limits": (["config/kenken_robot_limits.yaml"], "config/kenken_robot_limits.yaml"),
    }
    for target, (reals, base) in yaml_kinds.items():
        seeds = Seeds(target)
        for rel in reals:
            seeds.add("real-" + rel.replace("/", "_"), read(rel))
        yaml_malformed(seeds, read(base))
        # A file of another kind, which the reader must refuse cleanly.
        seeds.add("other-kind", read("studies/characteristic/passive_drop.yaml" if target != "scenario"
                                     else "studies/fsm_baseline.yaml"))

    baseline = hardware_text("studies/fsm_baseline.yaml", os.path.join(tmp, "baseline.yaml"))
    fast = hardware_text("results/fast_gait/best_params.yaml", os.path.join(tmp, "fast.yaml"))
    for target in ("hardware_params", "hardware_sealed"):
        seeds = Seeds(target)
        seeds.add("real-baseline", baseline)
        seeds.add("real-fast_gait", fast)
        body = baseline[: baseline.rfind(b"checksum: ")]
        yaml_malformed(seeds, body if target == "hardware_sealed" else baseline)
        seeds.add("checksum-wrong", body + b'checksum: "fnv1a64:0000000000000000"\n')
        seeds.add("checksum-unquoted", body + baseline[baseline.rfind(b"checksum: "):].replace(b'"', b""))
        seeds.add("checksum-missing", body)
        seeds.add("schema-2", baseline.replace(b"schema_version: 1", b"schema_version: 2"))

    sensor_log = os.path.join(tmp, "sensor.csv")
    subprocess.run([os.path.join(BUILD, "apps", "hoptune"), "simulate", "--duration", "1.0",
                    "--out", os.path.join(tmp, "sim"), "--sensor-log", sensor_log], cwd=ROOT,
                   check=True, stdout=subprocess.DEVNULL)
    command_log = os.path.join(tmp, "commands.csv")
    subprocess.run([os.path.join(BUILD, "apps", "hoptune-controller"), "--params",
                    os.path.join(tmp, "baseline.yaml"), "--limits", "config/kenken_robot_limits.yaml",
                    "--replay", sensor_log, "--out", command_log], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(sensor_log, "rb") as f:
        lines = f.readlines()
    comments = [l for l in lines if l.startswith(b"#")]
    header = next(l for l in lines if not l.startswith(b"#"))
    srows = [l for l in lines if not l.startswith(b"#")][1:]
    with open(command_log, "rb") as f:
        clines = f.readlines()
    cheader, crows = clines[0], clines[1:]
    # Samples worth having: the drop, touchdown, each phase change and the fall.
    picks = sorted({0, 1, 2} | {i for i in range(1, len(crows)) if crows[i].split(b",")[3] != crows[i - 1].split(b",")[3]})
    seeds = Seeds("sensor_log")
    seeds.add("real-first-100", b"".join(comments) + header + b"".join(srows[:100]))
    seeds.add("real-phase-changes", header + b"".join(srows[i] for i in picks if i < len(srows)))
    seeds.add("real-no-currents", b"seq,t,x,z,phi,q1,q2,q3,foot_switch\n"
              + b"".join(b",".join(r.split(b",")[:9]) + b"\n" for r in srows[:50]))
    csv_malformed(seeds, header, srows[:8])
    seeds.add("foot-switch-2", header + re.sub(rb",[01],([^,]*),([^,]*)$", rb",2,\1,\2", srows[0]))
    seeds = Seeds("command_log")
    seeds.add("real-first-100", cheader + b"".join(crows[:100]))
    seeds.add("real-phase-changes", cheader + b"".join(crows[i] for i in picks))
    seeds.add("real-fall", cheader + b"".join(crows[-20:]))
    csv_malformed(seeds, cheader, crows[:8])
    for name, (old, new) in {"status-unknown": (b",ok,", b",fine,"), "phase-unknown": (b",SWING,", b",JUMP,"),
                             "event-unknown": (b",none,", b",boom,"), "status-lower": (b",SWING,", b",swing,")}.items():
        seeds.add(name, cheader + crows[0].replace(old, new))

    sensors = sensor_frames([srows[i] for i in picks if i < len(srows)][:12])
    commands = command_frames([crows[i] for i in picks][:12])
    for target in ("frame", "frame_sealed"):
        seeds = Seeds(target)
        for i, frame in enumerate(sensors):
            seeds.add("real-sensor-%02d" % i, frame)
        for i, frame in enumerate(commands):
            seeds.add("real-command-%02d" % i, frame)
        frame_malformed(seeds, sensors[1], commands[-1])

    seeds = Seeds("state_file")
    states = ["results/fast_gait/stability/fixed_point_state.json"] + [
        "results/gait_library_period_one/%s/stability/fixed_point_state.json" % v
        for v in ("v_0.00", "v_0.50")]
    for rel in states:
        seeds.add("real-" + rel.replace("/", "_"), read(rel))
    json_malformed(seeds, read(states[0]))


if __name__ == "__main__":
    main()
