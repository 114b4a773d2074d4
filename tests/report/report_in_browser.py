#!/usr/bin/env python3
"""The HTML report of the paper example, opened in headless Chromium.

Generates the paper example's certified graph, writes its report, and asks
Debian's Chromium (installed by scripts/install-deps) for
  - the DOM after load: one state picture per state and one transition
    picture per transition of the graph file, and the graph picture;
  - a screenshot: a page was painted (the dark header band, the light page,
    many colours from the pictures), not a blank or an error page.
Standard library only (the PNG is decoded here).

Usage: report_in_browser.py CSGEN [--keep DIR]   (--keep: leave the report and
the screenshot in DIR, e.g. to refresh docs/)
"""

import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib


def fail(why):
    print("FAIL: " + why)
    sys.exit(1)


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        fail(" ".join(args[:3]) + " ... exited " + str(r.returncode) + ": " + r.stderr.strip()[-500:])
    return r


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB/RGBA PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("the screenshot is not a PNG")
    pos, idat = 8, b""
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            if depth != 8 or colour not in (2, 6):
                fail("unexpected PNG format (depth %d, colour type %d)" % (depth, colour))
        elif kind == b"IDAT":
            idat += body
    bpp = 4 if colour == 6 else 3
    raw = zlib.decompress(idat)
    stride, rows, prev, i = width * bpp, [], bytearray(width * bpp), 0
    for _ in range(height):
        filt, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if filt == 1:
                line[x] = (line[x] + a) & 255
            elif filt == 2:
                line[x] = (line[x] + b) & 255
            elif filt == 3:
                line[x] = (line[x] + ((a + b) >> 1)) & 255
            elif filt == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x:x + 3]) for x in range(0, stride, bpp)])
        prev = line
    return width, height, rows


def main():
    if len(sys.argv) < 2:
        fail("usage: report_in_browser.py CSGEN [--keep DIR]")
    csgen = sys.argv[1]
    keep = sys.argv[3] if len(sys.argv) > 3 and sys.argv[2] == "--keep" else None
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        fail("chromium not found (scripts/install-deps installs Debian's chromium)")
    tmp = tempfile.mkdtemp(prefix="csgen-report-")
    try:
        graph = os.path.join(tmp, "paper.json")
        report = os.path.join(tmp, "report.html")
        shot = os.path.join(tmp, "report.png")
        run([csgen, "generate", "--threads", "2", "-q", "-o", graph], timeout=900)
        run([csgen, "report", graph, "-o", report, "-q"], timeout=300)
        with open(graph) as f:
            g = json.load(f)
        states, transitions = len(g["states"]), len(g["transitions"])

        browser = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                   "--user-data-dir=" + os.path.join(tmp, "profile"), "--virtual-time-budget=5000"]
        dom = run(browser + ["--dump-dom", "file://" + report], timeout=600).stdout
        # The counts come from the graph file, the pictures from the DOM the browser built.
        state_pictures = len(re.findall(r'<svg[^>]*class="state-picture"', dom))
        transition_pictures = len(re.findall(r'<svg[^>]*class="transition-picture"', dom))
        if state_pictures != states:
            fail("%d state pictures in the DOM, the graph has %d states" % (state_pictures, states))
        if transition_pictures != transitions:
            fail("%d transition pictures in the DOM, the graph has %d transitions" % (transition_pictures, transitions))
        if '<div class="graph"><svg' not in dom:
            fail("no graph picture in the DOM")

        run(browser + ["--window-size=1280,1600", "--screenshot=" + shot, "file://" + report], timeout=600)
        width, height, rows = read_png(shot)
        if (width, height) != (1280, 1600):
            fail("screenshot is %dx%d, asked for 1280x1600" % (width, height))
        # The header band is dark (#1b2631), the page below it light.
        header = rows[20][600]
        page = rows[1500][5]
        if max(header) > 80:
            fail("the header band is not dark: %s (CSS not applied?)" % (header,))
        if min(page) < 200:
            fail("the page background is not light: %s" % (page,))
        colours = {px for row in rows[::8] for px in row[::8]}
        ink = sum(1 for row in rows[::8] for px in row[::8] if max(px) - min(px) > 40 or max(px) < 120)
        sampled = len(rows[::8]) * len(rows[0][::8])
        if len(colours) < 40:
            fail("only %d distinct colours in the screenshot: the pictures did not render" % len(colours))
        if ink < sampled // 50:
            fail("almost nothing drawn: %d of %d sampled pixels coloured or dark" % (ink, sampled))
        print("ok: %d state pictures, %d transition pictures, graph picture; screenshot %dx%d with %d colours, "
              "%.1f%% ink" % (state_pictures, transition_pictures, width, height, len(colours), 100.0 * ink / sampled))
        if keep:
            os.makedirs(keep, exist_ok=True)
            shutil.copy(shot, os.path.join(keep, "report-screenshot.png"))
            shutil.copy(report, os.path.join(keep, "report.html"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
