#!/usr/bin/python3
"""Checks of a written report folder (see CMakeLists.txt beside this file).

  check_report.py schema SCHEMA DIR...   report.json of each DIR validates; a
                                         report without a required key does not
  check_report.py svg DIR                every listed plot is well-formed SVG with
                                         polylines and its axis labels
  check_report.py png RSVG_CONVERT DIR   each plot converts to a non-trivial PNG, and
                                         every label it draws lies inside the picture
  check_report.py png-catches RSVG DIR   that label check fails on bad copies of a plot
  check_report.py same DIR1 DIR2         the two folders are byte-identical
  check_report.py links DIR...           every relative link of DIR/report.md names a
                                         file in DIR, every #anchor a heading of it
"""
import copy
import re
import json
import zlib
import os
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import jsonschema

SVG = "{http://www.w3.org/2000/svg}"

# Axis labels each plot of the sample compile (a servo, limits [-5, 5], steps
# of +-2) must carry, from compiler/report/report_plots.cc.
LABELS = {
    "step_response.svg": ["time t (s)", "output y (output units)", "y, r0 = +2", "y, r0 = -2"],
    "control_effort.svg": ["time t (s)", "actuator input (input units)", "umax = 5", "umin = -5"],
    "u_histogram.svg": ["controller output u (input units)", "probability density (1/(input units))"],
    "loop_bode_magnitude.svg": ["frequency \u03c9 (rad/s)", "magnitude (dB)", "loop L", "0 dB"],
    "loop_bode_phase.svg": ["frequency \u03c9 (rad/s)", "phase (deg)", "complementary sensitivity T"],
    "nyquist.svg": ["Re L", "Im L", "critical point -1", "unit circle"],
}


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def load(folder):
    with open(os.path.join(folder, "report.json"), encoding="utf-8") as f:
        return json.load(f)


def check_schema(schema_path, folders):
    with open(schema_path, encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    for folder in folders:
        report = load(folder)
        errors = sorted(validator.iter_errors(report), key=lambda e: list(e.path))
        for e in errors:
            print("%s: /%s: %s" % (folder, "/".join(map(str, e.path)), e.message))
        if errors:
            fail("%s/report.json does not match the schema" % folder)
    # The schema can fail: a report without verification, with a number as
    # "infinity" or with a bad plot name is rejected.
    report = load(folders[0])
    # A figure written twice (an unknown key) is rejected too.
    for mutate in (lambda r: r.pop("verification"),
                   lambda r: r["existence"].__setitem__("C0", "infinity"),
                   lambda r: r["verification"].pop("saturated_fraction"),
                   lambda r: r["plots"].append({"file": "../x.svg", "caption": ""}),
                   lambda r: r["design"].__setitem__("N", 1.0),
                   lambda r: r["existence"].__setitem__("bound", 5.05)):
        bad = copy.deepcopy(report)
        mutate(bad)
        if validator.is_valid(bad):
            fail("the schema accepts a broken report")
    print("%d passed, 0 failed" % (len(folders) + 6))


def text_of(element):
    return "".join(element.itertext())


def check_svg(folder):
    report = load(folder)
    plots = [p["file"] for p in report["plots"]]
    if sorted(plots) != sorted(LABELS):
        fail("plots listed: %s" % plots)
    for name in plots:
        root = ET.parse(os.path.join(folder, name)).getroot()  # raises on malformed XML
        if root.tag != SVG + "svg":
            fail("%s: root is %s" % (name, root.tag))
        polylines = root.findall(".//" + SVG + "polyline")
        if len(polylines) < 10:
            fail("%s: only %d polylines" % (name, len(polylines)))
        texts = [text_of(t) for t in root.iter(SVG + "text")]
        for label in LABELS[name]:
            # A locus's legend entry may name the points it leaves beyond the
            # view: "open-loop poles (1 beyond the view: -100)".
            if not any(t == label or re.fullmatch(re.escape(label) + r" \([0-9]+ beyond the view: .+\)", t)
                       for t in texts):
                fail("%s: no text %r among %s" % (name, label, texts))
    md = open(os.path.join(folder, "report.md"), encoding="utf-8").read()
    for name in plots:
        if "](%s)" % name not in md:
            fail("report.md does not link %s" % name)
    print("%d passed, 0 failed" % len(plots))


def stroke_colors(path):
    """The stroke colours of the polylines of an SVG (a series is found by its
    colour, compiler/report/svg_plot.h SeriesColors())."""
    root = ET.parse(path).getroot()
    return {p.get("stroke") for p in root.iter(SVG + "polyline")}


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        fail("%s is not a PNG" % path)
    return struct.unpack(">II", head[16:24])


def png_pixels(path):
    """(width, height, rows) of an 8-bit RGBA or RGB PNG (what rsvg-convert
    writes), rows a list of bytes, the scanline filters undone."""
    with open(path, "rb") as f:
        data = f.read()
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or color not in (2, 6) or interlace:
                fail("%s: PNG of depth %d, colour type %d, interlace %d" % (path, depth, color, interlace))
            channels = 4 if color == 6 else 3
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up, corner = prev[i], prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 0xFF
            elif kind == 2:
                line[i] = (line[i] + up) & 0xFF
            elif kind == 3:
                line[i] = (line[i] + ((left + up) >> 1)) & 0xFF
            elif kind == 4:
                pa, pb, pc = abs(up - corner), abs(left - corner), abs(left + up - 2 * corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 0xFF
            elif kind != 0:
                fail("%s: PNG scanline filter %d" % (path, kind))
        rows.append(bytes(line))
        prev = line
    return width, height, rows


# The margin, in SVG units, drawn around the canvas to see what falls off it.
MARGIN = 150


def check_labels_inside(rsvg, svg_path, tmp):
    """Every label inside the picture, by rendering: the plot drawn on a
    canvas MARGIN larger on each side with the text clipping removed, once with
    its labels and once without; the two pictures may differ only inside the
    original canvas (a label cut at the edge, or outside it, shows beyond)."""
    text = open(svg_path, encoding="utf-8").read()
    m = re.search(r'viewBox="0 0 ([0-9.]+) ([0-9.]+)"', text)
    if not m:
        fail("%s: no viewBox from the origin" % svg_path)
    w, h = float(m.group(1)), float(m.group(2))
    wide = text.replace(m.group(0), 'viewBox="%g %g %g %g"' % (-MARGIN, -MARGIN, w + 2 * MARGIN, h + 2 * MARGIN))
    # A third of the size in pixels: a label is still several pixels of ink.
    wide = re.sub(r'width="[0-9.]+pt"', 'width="%gpx"' % ((w + 2 * MARGIN) / 3), wide, count=1)
    wide = re.sub(r'height="[0-9.]+pt"', 'height="%gpx"' % ((h + 2 * MARGIN) / 3), wide, count=1)
    wide, unclipped = re.subn(r'clip-path="url\(#text-clipping[0-9]*\)"', "", wide)
    bare, labels = re.subn(r"<text\b.*?</text>", "", wide, flags=re.S)
    if labels == 0:
        fail("%s: no label found to check" % svg_path)
    if unclipped == 0 or "url(#text-clipping" in wide:
        fail("%s: the labels' clipping was not removed (PLplot's SVG changed?): nothing would show "
             "beyond the canvas" % svg_path)
    # And each label's anchor, from its transform under the page's
    # matrix(1 0 0 -1 0 h), inside the canvas: a label drawn farther out
    # than the margin shows in neither picture.
    for m_text in re.finditer(r'<text\b[^>]*?transform="matrix\(([^)]*)\)"', text):
        tx, ty = (float(v) for v in m_text.group(1).split()[4:6])
        x, y = tx, h - ty
        if not (0.0 <= x <= w and 0.0 <= y <= h):
            fail("%s: a label anchored at (%g, %g), outside the %g x %g canvas" % (
                os.path.basename(svg_path), x, y, w, h))
    pictures = []
    for name, body in (("labelled", wide), ("bare", bare)):
        src, png = os.path.join(tmp, name + ".svg"), os.path.join(tmp, name + ".png")
        with open(src, "w", encoding="utf-8") as f:
            f.write(body)
        subprocess.run([rsvg, src, "-o", png], check=True)
        pictures.append(png_pixels(png))
    (width, height, a), (_, _, b) = pictures
    scale = width / (w + 2 * MARGIN)
    x0, x1 = int(MARGIN * scale), int((MARGIN + w) * scale)
    y0, y1 = int(MARGIN * scale), int((MARGIN + h) * scale)
    channels = len(a[0]) // width
    outside = []
    for y in range(height):
        if a[y] == b[y]:
            continue
        for x in range(width):
            # Anti-aliasing may spread an edge's ink by a pixel (3 SVG units).
            inside = x0 - 1 <= x <= x1 and y0 - 1 <= y <= y1
            if not inside and a[y][x * channels:(x + 1) * channels] != b[y][x * channels:(x + 1) * channels]:
                outside.append((x, y))
    if outside:
        xs, ys = [x for x, _ in outside], [y for _, y in outside]
        fail("%s: %d pixels of its labels outside the picture, in x %d..%d, y %d..%d (the picture is %d..%d, "
             "%d..%d)" % (os.path.basename(svg_path), len(outside), min(xs), max(xs), min(ys), max(ys), x0, x1,
                          y0, y1))


def check_png(rsvg, folder, names=None):
    report = load(folder)
    files = [p["file"] for p in report["plots"]] if names is None else names
    with tempfile.TemporaryDirectory() as tmp:
        for name in files:
            p = {"file": name}
            png = os.path.join(tmp, p["file"] + ".png")
            subprocess.run([rsvg, os.path.join(folder, p["file"]), "-o", png], check=True)
            width, height = png_size(png)
            size = os.path.getsize(png)
            # 900 x 500 pt at 96 dpi: 1200 x 667 px; a blank page compresses
            # to a few kB, a plot with curves and text to tens of kB.
            if width < 1000 or height < 500 or size < 15000:
                fail("%s: %dx%d px, %d bytes" % (p["file"], width, height, size))
            check_labels_inside(rsvg, os.path.join(folder, p["file"]), tmp)
    print("%d passed, 0 failed" % len(files))
    return len(files)


def check_png_catches(rsvg, folder):
    """The label check fails on copies of the folder's step response with a
    tick label moved to the right edge, beyond the margin, and with the
    labels' clipping renamed (each in a subprocess: fail() exits)."""
    svg = os.path.join(folder, "step_response.svg")
    text = open(svg, encoding="utf-8").read()
    first = re.search(r'(transform="matrix\(1\.000000 0\.000000 0\.000000 -1\.000000 )([0-9.]+)( [0-9.]+\)"\s*'
                      r'text-anchor=")middle"', text)
    if not first:
        fail("%s: no centred label to move" % svg)

    def moved(body, x, anchor):
        return body[:first.start()] + first.group(1) + x + first.group(3) + anchor + '"' + body[first.end():]

    cases = {
        "at the right edge": moved(text, "895", "start"),
        "beyond the margin": moved(text, "1400", "middle"),
        "with its clipping renamed": moved(text, "895", "start").replace("text-clipping", "label-clipping"),
    }
    here = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory() as tmp:
        for name, body in cases.items():
            bad = os.path.join(tmp, "step_response.svg")
            with open(bad, "w", encoding="utf-8") as f:
                f.write(body)
            r = subprocess.run([sys.executable, "-c", "import sys, tempfile; sys.path.insert(0, %r); import check_report "
                                "as c; c.check_labels_inside(%r, %r, tempfile.mkdtemp())" % (here, rsvg, bad)],
                               capture_output=True, text=True)
            if r.returncode == 0:
                fail("the label check passed a label %s" % name)
    print("%d passed, 0 failed" % len(cases))


def check_same(first, second):
    names = sorted(os.listdir(first))
    if names != sorted(os.listdir(second)):
        fail("different files: %s / %s" % (names, sorted(os.listdir(second))))
    for name in names:
        with open(os.path.join(first, name), "rb") as a, open(os.path.join(second, name), "rb") as b:
            if a.read() != b.read():
                fail("%s differs between two runs" % name)
    print("%d passed, 0 failed" % len(names))


# [text](target) and ![alt](target); the target ends at the first ')' or
# space (report.md writes no titles and no parentheses in targets).
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^\s*(```|~~~)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")


def github_slug(heading):
    """The anchor GitHub gives a Markdown heading: lowercase, every character
    that is not a letter, digit, space, '-' or '_' dropped, spaces to '-'."""
    text = heading.strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors_of(path):
    """The anchors of a Markdown file's headings (outside code fences), with
    GitHub's -1, -2 suffixes for repeated headings."""
    seen = {}
    anchors = set()
    fenced = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if FENCE.match(line):
                fenced = not fenced
                continue
            m = None if fenced else HEADING.match(line.rstrip("\n"))
            if not m:
                continue
            slug = github_slug(m.group(2))
            n = seen.get(slug, 0)
            seen[slug] = n + 1
            anchors.add(slug if n == 0 else "%s-%d" % (slug, n))
    return anchors


def link_errors(folder, text):
    """(links checked, errors) of the Markdown `text` read as DIR/report.md."""
    md = os.path.join(folder, "report.md")
    errors = []
    checked = 0
    for target in LINK.findall(text):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, mailto: ... not ours
            continue
        checked += 1
        name, _, anchor = target.partition("#")
        path = os.path.normpath(os.path.join(folder, name)) if name else md
        if os.path.dirname(path) != os.path.normpath(folder):
            errors.append("link %r leaves the output folder" % target)
        elif not os.path.isfile(path):
            errors.append("link %r: no file %s" % (target, os.path.basename(path)))
        elif anchor and not path.endswith(".md"):
            errors.append("link %r: an anchor into a non-Markdown file" % target)
        elif anchor and anchor not in anchors_of(path):
            errors.append("link %r: no heading of %s has the anchor #%s" % (target, os.path.basename(path), anchor))
    return checked, errors


def check_links(folders):
    total = 0
    for folder in folders:
        text = open(os.path.join(folder, "report.md"), encoding="utf-8").read()
        checked, errors = link_errors(folder, text)
        for e in errors:
            print("%s/report.md: %s" % (folder, e))
        if errors:
            fail("%s/report.md has links that do not resolve in the folder" % folder)
        if checked == 0:
            fail("%s/report.md has no relative link" % folder)
        total += checked
        # The check can fail: a wrong anchor, a missing file and a path out
        # of the folder are each caught.
        for bad in ("[x](qlc-theory.md#no-such-heading)", "[x](missing.svg)", "[x](../report.md)"):
            if not link_errors(folder, text + "\n" + bad + "\n")[1]:
                fail("the link check accepts %s" % bad)
    print("%d passed, 0 failed" % total)
    return total


def main(argv):
    if len(argv) >= 3 and argv[0] == "schema":
        check_schema(argv[1], argv[2:])
    elif len(argv) == 2 and argv[0] == "svg":
        check_svg(argv[1])
    elif len(argv) == 3 and argv[0] == "png":
        check_png(argv[1], argv[2])
    elif len(argv) == 3 and argv[0] == "png-catches":
        check_png_catches(argv[1], argv[2])
    elif len(argv) >= 2 and argv[0] == "links":
        check_links(argv[1:])
    elif len(argv) == 3 and argv[0] == "same":
        check_same(argv[1], argv[2])
    else:
        print(__doc__)
        sys.exit(2)


if __name__ == "__main__":
    main(sys.argv[1:])
