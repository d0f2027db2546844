#!/usr/bin/env python3
"""The gait viewer in a headless browser.

Runs `hoptune simulate --controller fsm --animate` (a 1.5 s forward hop of
the committed baseline), opens the page in headless Chromium at two times
through its URL hash (#t=T&paused), and checks what the page says it drew
(#frame-state): the robot is drawn (at least three link segments, hip and
toe inside the canvas) and the hip moved forward between the two times.
Then it takes a screenshot at both times and checks that each is a real
picture of the canvas size and that they differ.

Every program runs from an argument list; nothing goes through a shell.
Exits 77 (CTest's SKIP_RETURN_CODE) when Chromium is not installed.

    viewer_browser_test.py --hoptune BUILD/apps/hoptune/hoptune --source SRC --work DIR
        [--chromium PATH] [--screenshot-out docs/figures/viewer.png]

With --screenshot-out the screenshot at the later time is also copied there
(this is how docs/figures/viewer.png is made).
"""

import argparse
import html
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib

SKIP = 77
TIMES = (0.3, 1.2)  # [s] in the drop's flight, and mid-gait
WINDOW = (1280, 720)


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def run(argv, timeout):
    r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
    if r.returncode != 0:
        fail("%s exited %d:\n%s" % (argv[0], r.returncode, r.stderr.decode(errors="replace")[-3000:]))
    return r.stdout.decode(errors="replace")


def chromium_args(chromium, profile):
    return [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
            "--no-first-run", "--hide-scrollbars", "--user-data-dir=" + profile,
            "--virtual-time-budget=5000", "--window-size=%d,%d" % WINDOW]


def frame_state(chromium, profile, url):
    dom = run(chromium_args(chromium, profile) + ["--dump-dom", url], timeout=180)
    m = re.search(r'<pre id="frame-state">(.*?)</pre>', dom, re.S)
    if not m or not m.group(1).strip():
        fail("no #frame-state in the page's DOM for " + url + ":\n" + dom[:2000])
    return json.loads(html.unescape(m.group(1)))


def png_rows(path):
    """(width, height, the decompressed scanlines) of a PNG, filters left in."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + " is not a PNG")
    at, idat, width, height, bpp = 8, b"", 0, 0, 4
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            bpp = {2: 3, 6: 4, 0: 1, 4: 2}.get(colour, 4) * depth // 8
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw = zlib.decompress(idat)
    stride = 1 + width * bpp
    return width, height, [raw[i * stride:(i + 1) * stride] for i in range(height)]


def check_screenshot(path):
    if not os.path.exists(path):
        fail("no screenshot " + path)
    width, height, rows = png_rows(path)
    if (width, height) != WINDOW:
        fail("%s is %dx%d, not %dx%d" % (path, width, height, *WINDOW))
    # A blank page compresses to a few distinct bytes; the viewer's lines,
    # text and plots give many.
    distinct = len(set(b"".join(rows)))
    if distinct < 32:
        fail("%s looks blank (%d distinct bytes)" % (path, distinct))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hoptune", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--chromium", default="")
    ap.add_argument("--screenshot-out", default="")
    a = ap.parse_args()
    chromium = a.chromium or shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium or not os.path.exists(chromium):
        print("SKIP: chromium is not installed (apt-get install chromium)")
        return SKIP

    shutil.rmtree(a.work, ignore_errors=True)
    out = os.path.join(a.work, "run")
    profile = os.path.join(a.work, "profile")
    os.makedirs(profile)
    run([a.hoptune, "simulate", "--controller", "fsm",
         "--params", os.path.join(a.source, "studies/fsm_baseline.yaml"),
         "--model", os.path.join(a.source, "studies/models/kenken.yaml"),
         "--speed", "0.75", "--duration", "1.5", "--animate", "--quiet", "--out", out], timeout=600)
    page = os.path.join(out, "animation.html")
    if not os.path.exists(page):
        fail("simulate --animate wrote no " + page)
    base = "file://" + os.path.abspath(page)

    states = []
    for t in TIMES:
        s = frame_state(chromium, profile, "%s#t=%g&paused" % (base, t))
        print("t = %g: %s" % (t, json.dumps(s)))
        if not s.get("paused"):
            fail("the page plays at #t=%g&paused" % t)
        if abs(s["t"] - t) > 0.0105:  # the last frame at or before t, frames 10 ms apart
            fail("frame at %g s shown for t = %g" % (s["t"], t))
        if s["segments"] < 3:
            fail("only %d link segments drawn at t = %g" % (s["segments"], t))
        w, h = s["canvas"]
        for name in ("hip_px", "toe_px"):
            x, y = s[name]
            if x is None or not (0 <= x <= w and 0 <= y <= h):
                fail("%s = %s is outside the %dx%d canvas at t = %g" % (name, s[name], w, h, t))
        states.append(s)
    if not states[1]["hip_x_m"] > states[0]["hip_x_m"] + 0.2:
        fail("the hip did not move forward: x = %s m, then %s m"
             % (states[0]["hip_x_m"], states[1]["hip_x_m"]))
    if states[0]["hip_px"] == states[1]["hip_px"]:
        fail("the hip is drawn at the same pixel at both times")

    shots = []
    for t in TIMES:
        png = os.path.join(a.work, "viewer_%g.png" % t)
        run(chromium_args(chromium, profile) + ["--screenshot=" + png, "%s#t=%g&paused" % (base, t)],
            timeout=180)
        shots.append(check_screenshot(png))
    differing = sum(1 for r0, r1 in zip(*shots) if r0 != r1)
    if differing < 20:
        fail("the screenshots at t = %g and %g differ in only %d rows" % (*TIMES, differing))
    print("screenshots differ in %d of %d rows" % (differing, len(shots[0])))
    if a.screenshot_out:
        shutil.copyfile(os.path.join(a.work, "viewer_%g.png" % TIMES[1]), a.screenshot_out)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
