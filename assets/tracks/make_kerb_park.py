#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes kerb_park.ini (run from this folder).

Kerb Park is a 3 km circuit for races of up to 12 cars. Its centreline is
a closed polygon of corner points, each rounded by a circular arc of its
own radius (as roads are laid out): straights between the arcs' tangent
points, so the curve closes by construction. Driven anticlockwise: a long
start/finish straight east into a hairpin, a right, a fast left sweeper, a
chicane on the back straight, a double-apex left, a fast right sweeper and
the last corner onto the straight.

Each wall is an offset of the centreline, kept nearer than the radius of
every corner whose inside it lies on, and the script checks that no wall
crosses itself or the other, and that every wall vertex keeps clear of the
whole line. Asphalt is split into simple polygons (one edge forward, the
other back); kerbs line each corner's apex; gravel traps lie outside the
slow corners; grass is the default surface. The line is the centreline,
sampled finer than the walls, from the start/finish line, in three
sectors.

Plain Python 3, no packages. The generated file is committed; rerun only
to change the layout.
"""
import math
import os

# Corner points: x, y (m) and the radius of the arc that rounds it (m).
CORNERS = [
    (1060.0, 0.0, 16.0),     # T1: hairpin at the end of the straight, its entry
    (1060.0, 44.0, 16.0),    # T1: the hairpin's exit
    (840.0, 110.0, 45.0),    # T2: right
    (760.0, 330.0, 150.0),   # T3: fast left sweeper
    (470.0, 330.0, 30.0),    # T4: chicane, left
    (440.0, 300.0, 36.0),    # T5: chicane, right
    (380.0, 300.0, 36.0),    # T6: chicane, right
    (350.0, 330.0, 30.0),    # T7: chicane, left
    (150.0, 330.0, 28.0),    # T8: double apex left, first
    (80.0, 250.0, 24.0),     # T9: double apex left, second
    (120.0, 150.0, 120.0),   # T10: fast right sweeper
    (-60.0, 0.0, 50.0),      # T11: last corner onto the straight
]
# Each corner point's name in the file's comments.
NAMES = ["T1 entry", "T1 exit", "T2", "T3", "T4", "T5", "T6", "T7", "T8", "T9", "T10", "T11"]
START_X = 200.0              # the start/finish line crosses the straight here (m)
HALF_WIDTH = 6.5             # asphalt either side of the line (m)
HAIRPIN_HALF_WIDTH = 7.5     # wider through the hairpin (m)
INNER_WALL = 22.0            # line to the infield wall, where the corners allow (m)
OUTER_WALL = 30.0            # line to the outer wall, where the corners allow (m)
WALL_SHARE = 0.7             # a wall keeps within this share of an inside corner's radius
WALL_EASE = 0.3              # and moves out by this much per metre along the line from it
KERB_WIDTH = 1.5
GRAVEL_DEPTH = 14.0          # gravel traps reach this far past the asphalt (m)
GRAVEL_RADIUS = 70.0         # corners up to this radius get a gravel trap
GRID_SLOTS = 12
GRID_GAP = 8.0               # between rows (m)
GRID_FIRST = 14.0            # the pole slot is this far behind the line (m)
GRID_SIDE = 3.0              # slots this far either side of the line (m)


def wrap(a):
    while a > math.pi:
        a -= 2 * math.pi
    while a <= -math.pi:
        a += 2 * math.pi
    return a


def pieces():
    """The centreline as straights and arcs, from the start/finish line.

    A straight is ("line", start, end); an arc ("arc", centre, radius, start
    angle, turn, corner index), turning anticlockwise for turn > 0."""
    n = len(CORNERS)
    arcs = []
    for i, (x, y, r) in enumerate(CORNERS):
        px, py, _ = CORNERS[i - 1]
        nx, ny, _ = CORNERS[(i + 1) % n]
        a_in = math.atan2(y - py, x - px)
        a_out = math.atan2(ny - y, nx - x)
        turn = wrap(a_out - a_in)
        t = r * math.tan(abs(turn) / 2)
        start = (x - t * math.cos(a_in), y - t * math.sin(a_in))
        end = (x + t * math.cos(a_out), y + t * math.sin(a_out))
        side = 1.0 if turn > 0 else -1.0
        centre = (start[0] - side * r * math.sin(a_in), start[1] + side * r * math.cos(a_in))
        polar = math.atan2(start[1] - centre[1], start[0] - centre[0])
        arcs.append({"start": start, "end": end, "centre": centre, "r": r, "polar": polar, "turn": turn,
                     "t": t, "a_in": a_in})
    for i in range(n):
        a, b = arcs[i], arcs[(i + 1) % n]
        gap = math.hypot(CORNERS[(i + 1) % n][0] - CORNERS[i][0], CORNERS[(i + 1) % n][1] - CORNERS[i][1])
        if a["t"] + b["t"] > gap + 1e-9:
            raise SystemExit("corners %d and %d: their arcs overlap (%.1f m of tangents on %.1f m)"
                             % (i + 1, (i + 2) % n + 1, a["t"] + b["t"], gap))
    # The straight into T1 holds the start/finish line.
    last = arcs[-1]["end"]
    first = arcs[0]["start"]
    if not (last[0] < START_X < first[0]) or abs(last[1]) > 1e-9 or abs(first[1]) > 1e-9:
        raise SystemExit("the start/finish must lie on the straight along y = 0")
    out = [("line", (START_X, 0.0), first)]
    for i in range(n):
        a = arcs[i]
        out.append(("arc", a["centre"], a["r"], a["polar"], a["turn"], i))
        nxt = arcs[(i + 1) % n]["start"] if i + 1 < n else (START_X, 0.0)
        if math.hypot(nxt[0] - a["end"][0], nxt[1] - a["end"][1]) > 1e-6:
            out.append(("line", a["end"], nxt))
    return out


def sample(straight_step, arc_step_deg):
    """Centreline samples (x, y, heading, piece index, signed curvature),
    from the start/finish line round to just before it."""
    pts = []
    for k, p in enumerate(pieces()):
        if p[0] == "line":
            (ax, ay), (bx, by) = p[1], p[2]
            length = math.hypot(bx - ax, by - ay)
            m = max(1, int(math.ceil(length / straight_step)))
            h = math.atan2(by - ay, bx - ax)
            for i in range(m):
                u = i / m
                pts.append((ax + (bx - ax) * u, ay + (by - ay) * u, h, k, 0.0))
        else:
            _, (cx, cy), r, polar, turn, _ = p
            m = max(2, int(math.ceil(math.degrees(abs(turn)) / arc_step_deg)))
            side = 1.0 if turn > 0 else -1.0
            for i in range(m):
                a = polar + turn * i / m
                pts.append((cx + r * math.cos(a), cy + r * math.sin(a), a + side * math.pi / 2, k, side / r))
    return pts


def half_width(p, along, length):
    """The asphalt either side at a sample: wider through the hairpin, easing
    back over 40 m either side of it."""
    return HALF_WIDTH + (HAIRPIN_HALF_WIDTH - HALF_WIDTH) * hairpin_share(along, length)


HAIRPIN = None  # (from, to) distance along the line, set by main()


def hairpin_share(along, length):
    a, b = HAIRPIN
    if a <= along <= b:
        return 1.0
    d = min(abs(along - a), abs(along - b), abs(along - a + length), abs(along - b - length))
    return max(0.0, 1.0 - d / 40.0)


def distances(pts):
    along = [0.0]
    for i in range(1, len(pts)):
        along.append(along[-1] + math.hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]))
    n = len(pts)
    length = along[-1] + math.hypot(pts[0][0] - pts[-1][0], pts[0][1] - pts[-1][1])
    return along, length


def offset(p, d):
    """The point d metres to the left of sample p (right for d < 0)."""
    x, y, h = p[0], p[1], p[2]
    return (x - d * math.sin(h), y + d * math.cos(h))


def wall_offsets(pts, along, length, limit, side):
    """How far each wall vertex lies from the line: at most `limit`, and
    within WALL_SHARE of the radius of every corner on that side, plus
    WALL_EASE of the distance to it, so the wall eases in and out (side 1:
    left-hand corners, for the infield wall)."""
    out = []
    for i, p in enumerate(pts):
        d = limit
        for j, q in enumerate(pts):
            if q[4] * side > 0:
                gap = abs(along[i] - along[j])
                gap = min(gap, length - gap)
                d = min(d, WALL_SHARE / abs(q[4]) + WALL_EASE * gap)
        out.append(d)
    return out


def segments_cross(a, b, c, d):
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    return o1 * o2 < 0 and o3 * o4 < 0


def point_segment(p, a, b):
    vx, vy = b[0] - a[0], b[1] - a[1]
    l2 = vx * vx + vy * vy
    u = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * vx + (p[1] - a[1]) * vy) / l2))
    return math.hypot(p[0] - a[0] - u * vx, p[1] - a[1] - u * vy)


def check_walls(walls, line, widths):
    """No wall crosses itself or another; every wall vertex lies further from
    the line than the track's width there plus 3 m."""
    segs = []
    for w, pts in enumerate(walls):
        for i in range(len(pts)):
            segs.append((w, i, pts[i], pts[(i + 1) % len(pts)]))
    for i in range(len(segs)):
        for j in range(i + 1, len(segs)):
            wi, ii, a, b = segs[i]
            wj, ij, c, d = segs[j]
            if wi == wj and (abs(ii - ij) <= 1 or abs(ii - ij) == len(walls[wi]) - 1):
                continue
            if segments_cross(a, b, c, d):
                raise SystemExit("wall %d segment %d crosses wall %d segment %d" % (wi, ii, wj, ij))
    n = len(line)
    nearest = 1e9
    for w, pts in enumerate(walls):
        for q in pts:
            for i in range(n):
                d = point_segment(q, line[i], line[(i + 1) % n]) - widths[i]
                nearest = min(nearest, d)
                if d < 3.0:
                    raise SystemExit("wall %d vertex %.1f %.1f is %.1f m past the track's edge" % (w, q[0], q[1], d))
    return nearest


def fmt_list(key, items):
    lines, cur = [], ""
    for it in items:
        if cur and len(cur) + len(it) + 2 > 90:
            lines.append(cur + ",")
            cur = it
        else:
            cur = it if not cur else cur + ", " + it
    lines.append(cur)
    return key + " = " + "\n    ".join(lines)


def fmt_points(points):
    return fmt_list("points", ["%.2f %.2f" % q for q in points])


def main():
    global HAIRPIN
    plan = pieces()
    # The hairpin's extent along the line, for its width.
    fine = sample(5.0, 2.5)
    along, length = distances(fine)
    t1 = [along[i] for i in range(len(fine)) if plan[fine[i][3]][0] == "arc" and plan[fine[i][3]][5] in (0, 1)]
    HAIRPIN = (min(t1), max(t1))
    widths = [half_width(p, along[i], length) for i, p in enumerate(fine)]

    coarse = sample(20.0, 5.0)
    c_along, _ = distances(coarse)
    c_width = [half_width(p, c_along[i], length) for i, p in enumerate(coarse)]
    inner = wall_offsets(coarse, c_along, length, INNER_WALL, 1)
    outer = wall_offsets(coarse, c_along, length, OUTER_WALL, -1)
    inner_wall = [offset(p, inner[i]) for i, p in enumerate(coarse)]
    outer_wall = [offset(p, -outer[i]) for i, p in enumerate(coarse)]
    clearance = check_walls([outer_wall, inner_wall], [(p[0], p[1]) for p in fine], widths)

    # Sectors start before the sweeper T3 and before the double apex.
    def corner_start(c):
        return min(along[i] for i in range(len(fine)) if plan[fine[i][3]][0] == "arc" and plan[fine[i][3]][5] == c)

    sectors = [0.0, round(corner_start(3) - 60.0, 1), round(corner_start(8) - 80.0, 1)]

    n = len(coarse)
    out = []
    w = out.append
    w("# Kerb Park: a %.1f km circuit for kerb's races, generated by" % (length / 1000.0))
    w("# make_kerb_park.py (corner points rounded by arcs, driven anticlockwise).")
    w("#")
    w("# Format (see include/kerb/kerb_io.h): [track] name and default surface;")
    w("# each [wall] a polyline (closed = yes joins the last point to the first);")
    w("# each [zone] a polygon with a surface (asphalt, kerb, grass, gravel, ice),")
    w("# later zones winning where they overlap; [grid] start slots as")
    w("# x y heading (slots_deg: heading in degrees); [line] the track's line")
    w("# in driving order from the start/finish as x y width_left width_right,")
    w("# and the distance along it where each sector starts. Coordinates in")
    w("# metres, x east, y north. Lists continue on indented lines.")
    w("#")
    w("# Layout: a long start/finish straight along y = 0 driven east into a")
    w("# 16 m hairpin (T1), a 45 m right (T2), a fast 150 m left (T3), a")
    w("# left-right-right-left chicane of 30 and 36 m corners (T4-T7), a")
    w("# double-apex left of 28 and 24 m (T8-T9), a fast 120 m right (T10) and")
    w("# a 50 m left (T11) onto the straight. Asphalt 13 m wide (15 m through")
    w("# the hairpin), kerbs at every apex, gravel outside the slow corners,")
    w("# grass to the walls.")
    w("")
    w("[track]")
    w("name = Kerb Park")
    w("default_surface = grass")
    w("")
    w("[grid]")
    w("# %d slots, pole first: staggered rows %.0f m apart, %.0f m either side of the" % (GRID_SLOTS, GRID_GAP,
                                                                                       GRID_SIDE))
    w("# line, the pole %.0f m behind the start/finish." % GRID_FIRST)
    slots = ["%.1f %.1f 0" % (START_X - GRID_FIRST - GRID_GAP * i, GRID_SIDE if i % 2 == 0 else -GRID_SIDE)
             for i in range(GRID_SLOTS)]
    w(fmt_list("slots_deg", slots))
    w("")
    w("[line]")
    w("# The centreline, anticlockwise from the start/finish at x = %.0f m, with" % START_X)
    w("# the asphalt's half width either side.")
    w(fmt_list("points", ["%.3f %.3f %.2f %.2f" % (p[0], p[1], widths[i], widths[i]) for i, p in enumerate(fine)]))
    w("sectors = " + ", ".join("%.1f" % d for d in sectors))
    w("")
    w("# Outer wall.")
    w("[wall]")
    w("closed = yes")
    w(fmt_points(outer_wall))
    w("")
    w("# Infield wall.")
    w("[wall]")
    w("closed = yes")
    w(fmt_points(inner_wall))

    def run(first, count):
        return [(first + i) % n for i in range(count + 1)]

    # Gravel first, so that asphalt and kerbs win where they meet it: outside
    # every slow corner, on to 40 m past its exit.
    zones = 0
    for k, p in enumerate(plan):
        if p[0] != "arc" or p[2] > GRAVEL_RADIUS:
            continue
        idx = [i for i in range(n) if coarse[i][3] == k]
        extra = 0
        while extra < 2 and plan[coarse[(idx[-1] + extra + 1) % n][3]][0] == "line":
            extra += 1
        idx = run(idx[0], len(idx) + extra - 1)
        side = -1.0 if p[4] > 0 else 1.0   # the outside
        limit = outer if side < 0 else inner
        near = [offset(coarse[i], side * c_width[i]) for i in idx]
        far = [offset(coarse[i], side * min(c_width[i] + GRAVEL_DEPTH, limit[i] - 1.0)) for i in reversed(idx)]
        w("")
        w("# Gravel outside %s." % NAMES[p[5]])
        w("[zone]")
        w("surface = gravel")
        w(fmt_points(near + far))
        zones += 1
    # Asphalt: one polygon per piece, sharing its end samples with the next.
    for k, p in enumerate(plan):
        idx = [i for i in range(n) if coarse[i][3] == k]
        idx.append((idx[-1] + 1) % n)
        left = [offset(coarse[i], c_width[i]) for i in idx]
        right = [offset(coarse[i], -c_width[i]) for i in reversed(idx)]
        w("")
        w("# Asphalt, %s." % (NAMES[p[5]] if p[0] == "arc" else "straight"))
        w("[zone]")
        w("surface = asphalt")
        w(fmt_points(left + right))
        zones += 1
    # Kerbs on the inside of every corner, over the middle of its arc.
    for k, p in enumerate(plan):
        if p[0] != "arc":
            continue
        idx = [i for i in range(n) if coarse[i][3] == k]
        cut = len(idx) // 5
        idx = idx[cut:len(idx) - cut] if len(idx) - 2 * cut >= 2 else idx
        idx.append((idx[-1] + 1) % n)
        side = 1.0 if p[4] > 0 else -1.0
        a = [offset(coarse[i], side * c_width[i]) for i in idx]
        b = [offset(coarse[i], side * (c_width[i] + KERB_WIDTH)) for i in reversed(idx)]
        w("")
        w("# Kerb, %s apex." % NAMES[p[5]])
        w("[zone]")
        w("surface = kerb")
        w(fmt_points(a + b))
        zones += 1
    with open("kerb_park.ini.tmp", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace("kerb_park.ini.tmp", "kerb_park.ini")
    print("line %.0f m, %d points, sectors from %s m; walls %d + %d points, %d zones; "
          "walls at least %.1f m past the track's edge"
          % (length, len(fine), ", ".join("%.1f" % d for d in sectors), len(outer_wall), len(inner_wall), zones,
             clearance))


if __name__ == "__main__":
    main()
