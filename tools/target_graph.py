#!/usr/bin/env python3
"""Draws hoptune's CMake target graph as an SVG in layers: docs/architecture.svg.

Input is the Graphviz file that `cmake --graphviz=FILE` writes; Graphviz
itself is not needed. The project's targets (names starting with "hoptune")
are boxes, one row per layer: a library's layer is the longest chain of
project libraries below it (hoptune_common at the bottom), and the programs
form the top row. An arrow A -> B means "A links B": solid for PUBLIC, dashed
for PRIVATE (a static library still passes it on as $<LINK_ONLY:B>), dotted
for INTERFACE. The external libraries a target links directly are listed in
its box; what they link in turn is left out.

Each arrow and each listed external library carries data-* attributes, so
--check can compare a committed SVG with the graph CMake has now.

Usage (docs/install.md, "The target graph"):
  tools/target_graph.py --build build -o docs/architecture.svg
      configure the source tree of build/ again in a scratch folder with
      --graphviz (tests and benchmarks off; Simbody_DIR and
      HOPTUNE_SIMBODY_NDEBUG taken from build/CMakeCache.txt) and draw it
  tools/target_graph.py --build build --check docs/architecture.svg
      exit 1, listing the differences, if the SVG's targets, arrows or
      external libraries differ from that graph
  tools/target_graph.py --dot FILE ...
      the same from a Graphviz file written before
Standard library only.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape, quoteattr

PROJECT_PREFIX = "hoptune"
SCOPES = {"": "public", "dotted": "private", "dashed": "interface"}  # CMake 3.17+ styles
SVG_NS = "http://www.w3.org/2000/svg"

# Drawing sizes [px]. Text widths are estimated (no font metrics here): about
# 0.6 em per character for a sans-serif face, generous so that text fits.
TITLE_FONT = 13
TEXT_FONT = 10.5
LINE_GAP = 4
PAD_X = 10
PAD_Y = 7
NODE_GAP = 28
ROW_GAP = 62
MARGIN = 20


# ---------------------------------------------------------------- reading ---

def read_dot(text):
    """Returns (nodes, edges): nodes {id: (name, alias, shape)}, edges
    [(from_id, to_id, scope)], legend excluded."""
    nodes, edges = {}, []
    node_re = re.compile(r'^\s*"(node\d+)"\s*\[\s*label\s*=\s*"((?:[^"\\]|\\.)*)"\s*,\s*shape\s*=\s*(\w+)\s*\]')
    edge_re = re.compile(r'^\s*"(node\d+)"\s*->\s*"(node\d+)"\s*(?:\[\s*style\s*=\s*(\w+)\s*\])?')
    for line in text.splitlines():
        m = node_re.match(line)
        if m:
            label = m.group(2).split("\\n")
            alias = label[1].strip("()") if len(label) > 1 else ""
            nodes[m.group(1)] = (label[0], alias, m.group(3))
            continue
        m = edge_re.match(line)
        if m:
            style = m.group(3) or ""
            if style not in SCOPES:
                raise SystemExit(f"target_graph: unknown edge style '{style}' in: {line.strip()}")
            edges.append((m.group(1), m.group(2), SCOPES[style]))
    return nodes, edges


class Graph:
    """The project's part of the target graph."""

    def __init__(self, nodes, edges):
        self.kind = {}     # project target -> "library" | "executable"
        self.alias = {}
        for name, alias, shape in nodes.values():
            if name.startswith(PROJECT_PREFIX):
                self.kind[name] = "executable" if shape == "egg" else "library"
                self.alias[name] = alias
        self.links = set()      # (from, to, scope), both project targets
        self.externals = set()  # (target, external, scope)
        for a, b, scope in edges:
            na, nb = nodes[a][0], nodes[b][0]
            if na not in self.kind:
                continue  # what an external library links: not drawn
            if nb in self.kind:
                self.links.add((na, nb, scope))
            else:
                self.externals.add((na, nb, scope))

    def deps(self, name):
        return sorted({b for a, b, _ in self.links if a == name})

    def layers(self):
        """{target: layer}: libraries by their longest chain of project
        libraries below, programs one row above the highest library."""
        memo = {}

        def depth(name, seen=()):
            if name in seen:
                raise SystemExit(f"target_graph: link cycle through {name}")
            if name not in memo:
                below = [depth(d, seen + (name,)) + 1 for d in self.deps(name)
                         if self.kind[d] == "library"]
                memo[name] = max(below, default=0)
            return memo[name]

        libs = [n for n, k in self.kind.items() if k == "library"]
        layer = {n: depth(n) for n in libs}
        top = max(layer.values(), default=-1) + 1
        for n, k in self.kind.items():
            if k == "executable":
                layer[n] = top
        return layer


def graph_from_svg(path):
    """The targets, arrows and externals recorded in an SVG this script wrote."""
    root = ET.parse(path).getroot()
    kinds, links, externals = {}, set(), set()
    for el in root.iter():
        cls = el.get("class", "")
        if cls.startswith("target "):
            kinds[el.get("data-target")] = cls.split()[1]
        elif cls.startswith("link "):
            links.add((el.get("data-from"), el.get("data-to"), el.get("data-scope")))
        elif cls.startswith("external "):
            externals.add((el.get("data-target"), el.get("data-external"), el.get("data-scope")))
    return kinds, links, externals


# ----------------------------------------------------------------- layout ---

def short_name(external):
    """Compact display name of an external library (the SVG's data-*
    attributes keep the exact one)."""
    if os.path.isabs(external):
        base = os.path.basename(external)
        return re.sub(r"^lib|\.(so|a)(\.\d+)*$", "", base)
    if "::" in external:
        ns, name = external.split("::", 1)
        return name if ns == "PkgConfig" else ns
    return external


def text_width(text, size, bold=False):
    return len(text) * size * (0.66 if bold else 0.6)


class Box:
    def __init__(self, graph, name):
        self.name = name
        self.kind = graph.kind[name]
        self.alias = graph.alias[name]
        self.lines = []  # (scope, [externals])
        for scope in ("public", "interface", "private"):
            ext = sorted(e for t, e, s in graph.externals if t == name and s == scope)
            if ext:
                self.lines.append((scope, ext))
        title = name + (f"  ({self.alias})" if self.alias else "")
        self.title = title
        widths = [text_width(title, TITLE_FONT, bold=True)]
        for scope, ext in self.lines:
            widths.append(text_width(f"{scope}: " + ", ".join(short_name(e) for e in ext), TEXT_FONT))
        self.w = max(widths) + 2 * PAD_X
        self.h = 2 * PAD_Y + TITLE_FONT + len(self.lines) * (TEXT_FONT + LINE_GAP) + 2
        self.x = 0.0  # centre
        self.y = 0.0  # top


def layout(graph):
    layer = graph.layers()
    boxes = {n: Box(graph, n) for n in graph.kind}
    rows = {}
    for n, l in layer.items():
        rows.setdefault(l, []).append(n)
    top = max(rows)

    # Rows from the bottom up: each box is placed over the mean centre of the
    # boxes it links (barycentre), then overlaps are pushed apart.
    for l in sorted(rows):
        names = rows[l]

        def wanted(n):
            xs = [boxes[d].x for d in graph.deps(n) if layer[d] < l]
            return sum(xs) / len(xs) if xs else 0.0

        if l == 0:
            names.sort()
            x = 0.0
            for n in names:
                boxes[n].x = x + boxes[n].w / 2
                x += boxes[n].w + NODE_GAP
        else:
            names.sort(key=lambda n: (wanted(n), n))
            for n in names:
                boxes[n].x = wanted(n)
            for a, b in zip(names, names[1:]):
                lo = boxes[a].x + boxes[a].w / 2 + NODE_GAP + boxes[b].w / 2
                boxes[b].x = max(boxes[b].x, lo)
            # Shift the row back so that it is centred on what it wanted.
            shift = sum(boxes[n].x - wanted(n) for n in names) / len(names)
            for n in names:
                boxes[n].x -= shift
        rows[l] = names

    heights = {l: max(boxes[n].h for n in rows[l]) for l in rows}
    y = MARGIN + 34  # below the title
    for l in range(top, -1, -1):
        for n in rows.get(l, []):
            boxes[n].y = y + (heights[l] - boxes[n].h) / 2
        y += heights.get(l, 0) + ROW_GAP
    left = min(b.x - b.w / 2 for b in boxes.values())
    for b in boxes.values():
        b.x += MARGIN - left
    width = max(b.x + b.w / 2 for b in boxes.values()) + MARGIN
    return boxes, rows, width, y - ROW_GAP


# ---------------------------------------------------------------- drawing ---

STYLE = """
  text { font-family: 'DejaVu Sans', Verdana, Arial, sans-serif; fill: #1b1b1b; }
  .title { font-size: 15px; font-weight: bold; }
  .note { font-size: 10.5px; fill: #555; }
  .name { font-size: 13px; font-weight: bold; }
  .external { font-size: 10.5px; fill: #444; }
  rect.library { fill: #eef4fb; stroke: #3b6ea5; }
  rect.executable { fill: #fdf3e3; stroke: #b7791f; }
  path.public { stroke: #2d3e50; stroke-width: 1.4; fill: none; }
  path.private { stroke: #8a8f98; stroke-width: 1.2; fill: none; stroke-dasharray: 6 4; }
  path.interface { stroke: #8a8f98; stroke-width: 1.2; fill: none; stroke-dasharray: 2 3; }
"""


def route(start, end, a, b, boxes, rows, detours):
    """Waypoints that take an arrow past the boxes of the rows it crosses:
    straight on where it misses them, else down the nearer side of the box it
    would cut (arrows sharing a side are set apart)."""
    points = []
    (x1, y1), (x2, y2) = start, end
    for l in sorted(rows, reverse=True):
        row = [boxes[n] for n in rows[l] if n not in (a, b)]
        if not row:
            continue
        top = min(r.y for r in row)
        bottom = max(r.y + r.h for r in row)
        if not (y1 < top and bottom < y2):
            continue
        px, py = points[-1] if points else (x1, y1)
        x = px + (x2 - px) * ((top + bottom) / 2 - py) / (y2 - py)
        for r in row:
            left, right = r.x - r.w / 2, r.x + r.w / 2
            if left - 8 <= x <= right + 8:
                side = "left" if x < r.x else "right"
                k = detours.get((r.name, side), 0)
                detours[(r.name, side)] = k + 1
                offset = NODE_GAP / 2 - 4 + 6 * k
                x = left - offset if side == "left" else right + offset
                break
        else:
            continue
        points += [(x, top - 4), (x, bottom + 4)]
    return points


def smooth(points):
    """SVG path through the points (Catmull-Rom as cubic Bezier), leaving
    and entering vertically."""
    d = max(abs(points[-1][1] - points[0][1]) / 2, 20)
    ext = [(points[0][0], points[0][1] - d)] + points + [(points[-1][0], points[-1][1] + d)]
    path = f"M{points[0][0]:.1f},{points[0][1]:.1f}"
    for i in range(1, len(ext) - 2):
        p0, p1, p2, p3 = ext[i - 1], ext[i], ext[i + 1], ext[i + 2]
        c1 = (p1[0] + (p2[0] - p0[0]) / 6, p1[1] + (p2[1] - p0[1]) / 6)
        c2 = (p2[0] - (p3[0] - p1[0]) / 6, p2[1] - (p3[1] - p1[1]) / 6)
        path += f" C{c1[0]:.1f},{c1[1]:.1f} {c2[0]:.1f},{c2[1]:.1f} {p2[0]:.1f},{p2[1]:.1f}"
    return path


def svg(graph):
    boxes, rows, width, bottom = layout(graph)

    # Arrows: leave the bottom of the linking box and enter the top of the
    # linked one, spread along each edge in the order of the other ends.
    out_ports, in_ports = {}, {}
    for a, b, scope in graph.links:
        out_ports.setdefault(a, []).append(b)
        in_ports.setdefault(b, []).append(a)

    def port(box, others, other):
        others = sorted(others, key=lambda o: (boxes[o].x, o))
        k = others.index(other)
        span = box.w * 0.6
        return box.x - span / 2 + span * (k + 1) / (len(others) + 1)

    detours = {}
    arrows = []
    for a, b, scope in sorted(graph.links):
        ba, bb = boxes[a], boxes[b]
        start = (port(ba, out_ports[a], b), ba.y + ba.h)
        end = (port(bb, in_ports[b], a), bb.y)
        arrows.append((a, b, scope, [start] + route(start, end, a, b, boxes, rows, detours) + [end]))
    # Detours may pass outside the boxes: widen the picture to hold them.
    xs = [x for *_, points in arrows for x, _ in points]
    shift = max(0.0, MARGIN - min(xs, default=MARGIN))
    width = max(width, max(xs, default=0) + MARGIN) + shift

    out = []
    legend_y = bottom + 26
    height = legend_y + 40
    out.append(f'<svg xmlns="{SVG_NS}" width="{width:.0f}" height="{height:.0f}" '
               f'viewBox="0 0 {width:.0f} {height:.0f}">')
    # (No double hyphen may appear inside an XML comment.)
    out.append("<!-- Generated by tools/target_graph.py from the Graphviz output of CMake; "
               "do not edit. To regenerate, see docs/install.md. -->")
    out.append(f"<style>{STYLE}</style>")
    out.append("<defs>")
    for scope, colour in (("public", "#2d3e50"), ("private", "#8a8f98"), ("interface", "#8a8f98")):
        out.append(f'<marker id="arrow-{scope}" viewBox="0 0 10 10" refX="10" refY="5" '
                   f'markerWidth="7" markerHeight="7" orient="auto-start-reverse">'
                   f'<path d="M0,0 L10,5 L0,10 z" fill="{colour}"/></marker>')
    out.append("</defs>")
    out.append('<rect width="100%" height="100%" fill="white"/>')
    out.append(f'<text class="title" x="{MARGIN}" y="{MARGIN + 12}">hoptune: CMake targets in layers</text>')
    out.append(f'<g transform="translate({shift:.1f},0)">')
    for a, b, scope, points in arrows:
        out.append(f'<path class="link {scope}" data-from={quoteattr(a)} data-to={quoteattr(b)} '
                   f'data-scope="{scope}" marker-end="url(#arrow-{scope})" d="{smooth(points)}"/>')

    for name in sorted(boxes):
        b = boxes[name]
        left = b.x - b.w / 2
        out.append(f'<g class="target {b.kind}" data-target={quoteattr(name)}>')
        out.append(f'<rect class="{b.kind}" x="{left:.1f}" y="{b.y:.1f}" width="{b.w:.1f}" '
                   f'height="{b.h:.1f}" rx="5"/>')
        ty = b.y + PAD_Y + TITLE_FONT - 2
        out.append(f'<text class="name" x="{b.x:.1f}" y="{ty:.1f}" text-anchor="middle">'
                   f'{escape(b.title)}</text>')
        for scope, ext in b.lines:
            ty += TEXT_FONT + LINE_GAP
            spans = ", ".join(
                f'<tspan class="external {scope}" data-target={quoteattr(name)} '
                f'data-external={quoteattr(e)} data-scope="{scope}">{escape(short_name(e))}</tspan>'
                for e in ext)
            out.append(f'<text class="external" x="{b.x:.1f}" y="{ty:.1f}" text-anchor="middle">'
                       f'{scope}: {spans}</text>')
        out.append("</g>")
    out.append("</g>")

    # Legend.
    x = MARGIN
    y = legend_y
    for scope, words in (("public", "PUBLIC"), ("private", "PRIVATE (static: $<LINK_ONLY:>)"),
                         ("interface", "INTERFACE")):
        out.append(f'<path class="{scope}" marker-end="url(#arrow-{scope})" d="M{x},{y} L{x + 34},{y}"/>')
        out.append(f'<text class="note" x="{x + 40}" y="{y + 4}">{escape(words)}</text>')
        x += 40 + text_width(words, 10.5) + 24
    out.append(f'<text class="note" x="{MARGIN}" y="{y + 24}">A → B: A links B. In each box: the '
               f'external libraries it links directly. Layers: longest chain of project libraries '
               f'below; programs on top.</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------- main ---

def read_cache(build):
    cache = {}
    with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^([A-Za-z0-9_.+-]+):[A-Z]+=(.*)$", line.rstrip("\n"))
            if m:
                cache[m.group(1)] = m.group(2)
    return cache


def dot_from_build(build, cmake):
    """Configures build/'s source tree in a scratch folder with --graphviz."""
    cache = read_cache(build)
    source = cache["CMAKE_HOME_DIRECTORY"]
    cmake = cmake or cache.get("CMAKE_COMMAND", "cmake")
    args = ["-DHOPTUNE_BUILD_TESTS=OFF", "-DHOPTUNE_BUILD_BENCHMARKS=OFF"]
    for key in ("Simbody_DIR", "HOPTUNE_SIMBODY_NDEBUG", "CMAKE_CXX_COMPILER", "CMAKE_BUILD_TYPE"):
        if cache.get(key):
            args.append(f"-D{key}={cache[key]}")
    with tempfile.TemporaryDirectory(prefix="target_graph-") as scratch:
        with open(os.path.join(scratch, "CMakeGraphVizOptions.cmake"), "w", encoding="utf-8") as f:
            f.write("set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)\nset(GRAPHVIZ_GENERATE_DEPENDERS FALSE)\n")
        dot = os.path.join(scratch, "targets.dot")
        r = subprocess.run([cmake, "-S", source, "-B", scratch, *args, f"--graphviz={dot}"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0 or not os.path.exists(dot):
            sys.stderr.write(r.stdout)
            raise SystemExit(f"target_graph: configuring {source} with --graphviz failed")
        with open(dot, encoding="utf-8") as f:
            return f.read()


def check(graph, path):
    kinds, links, externals = graph_from_svg(path)
    problems = []
    for what, have, want in (("target", set(kinds.items()), set(graph.kind.items())),
                             ("arrow", links, graph.links),
                             ("external library", externals, graph.externals)):
        for item in sorted(want - have):
            problems.append(f"  in CMake's graph, not in the SVG: {what} {item}")
        for item in sorted(have - want):
            problems.append(f"  in the SVG, not in CMake's graph: {what} {item}")
    if problems:
        print(f"{path} differs from the CMake target graph:\n" + "\n".join(problems))
        print("regenerate: python3 tools/target_graph.py --build build -o docs/architecture.svg")
        return 1
    print(f"{path}: {len(kinds)} targets, {len(links)} arrows, {len(externals)} external links, "
          "as in CMake's graph")
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--dot", help="a file written by cmake --graphviz")
    src.add_argument("--build", help="a configured build folder: configure its source again with --graphviz")
    p.add_argument("--cmake", help="the cmake to run (default: the build's)")
    act = p.add_mutually_exclusive_group(required=True)
    act.add_argument("-o", "--output", help="write the SVG here")
    act.add_argument("--check", metavar="SVG", help="compare this SVG with the graph")
    a = p.parse_args()

    if a.dot:
        with open(a.dot, encoding="utf-8") as f:
            text = f.read()
    else:
        text = dot_from_build(a.build, a.cmake)
    graph = Graph(*read_dot(text))
    if not graph.kind:
        raise SystemExit("target_graph: no hoptune targets in the graph")
    if a.check:
        return check(graph, a.check)
    with open(a.output, "w", encoding="utf-8") as f:
        f.write(svg(graph))
    print(f"wrote {a.output}: {len(graph.kind)} targets, {len(graph.links)} arrows")
    return 0


if __name__ == "__main__":
    sys.exit(main())
