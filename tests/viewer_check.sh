#!/bin/sh
# SPDX-License-Identifier: MIT
# viewer_check.sh REPLAY SOURCE_DIR WORK_DIR [CHROMIUM]
#
# kerb-replay's HTML page in a real browser, Chromium headless, from file://:
# - a 60 s lap at 60 Hz makes a page under 2 MB;
# - the page loads with nothing on the console and no script errors;
# - at t = 12.5 s (set in the URL) the pixel under the car's position in the
#   trajectory CSV is the car's colour, and so is one 1.6 m ahead of it
#   (inside the 4.57 m body), but not 2.8 m ahead nor 20 m to its side: the
#   car is drawn where it was, to scale;
# - pressing the play button advances time;
# - the lap timer kerb-replay ran (kerb_lap_timer) and the page agree: at
#   t = 12.5 s the page's current lap (window.kerbViewer.lap) is the time
#   since the lap's start kerb-replay printed, within 1e-6 s, and its lap
#   clock shows it to the millisecond; at t = 59 s its last and best laps
#   are the lap time kerb-replay printed;
# - the start/finish line is drawn: at t = 0 the pixel 3 m left of the
#   line's first point (from the track file) is white, 3 m before it not;
# - a screenshot, for the README (WORK_DIR/viewer.png).
# Exits 77 (skipped) when Chromium is not installed.
set -eu
replay=$1
source_dir=$2
work=$3
chromium=${4:-}
if [ -z "$chromium" ] || [ ! -x "$chromium" ]; then
    chromium=$(command -v chromium || command -v chromium-browser || true)
fi
if [ -z "$chromium" ]; then
    echo "chromium is not installed: skipped"
    exit 77
fi

fail() {
    echo "FAIL: $*" >&2
    exit 1
}

rm -rf "$work"
mkdir -p "$work"
# From the source tree, so that the page's title names the files as the
# README's command does.
(cd "$source_dir" && "$replay" --car assets/cars/corvette_c5.ini --inputs assets/inputs/lap_kerb_ring.csv \
    --track assets/tracks/kerb_ring.ini --duration 60 --out "$work/lap.csv" --html "$work/lap.html") \
    >"$work/replay.txt" || fail "kerb-replay failed"
size=$(wc -c <"$work/lap.html")
echo "page: $size bytes for 60 s at 60 Hz"
[ "$size" -lt 2000000 ] || fail "the page is $size bytes, over 2 MB"

# The car's recorded pose at t = 12.5 s, and the points to probe.
t=12.5
probes=$(awk -F, -v t="$t" 'NR > 1 && $1 == t {
    c = cos($4); s = sin($4)
    printf "%.4f,%.4f;%.4f,%.4f;%.4f,%.4f;%.4f,%.4f", $2, $3, $2 + 1.6 * c, $3 + 1.6 * s,
           $2 + 2.8 * c, $3 + 2.8 * s, $2 - 20 * s, $3 + 20 * c }' "$work/lap.csv")
[ -n "$probes" ] || fail "no row at t = $t in the trajectory"
echo "probes (world m): $probes"

url="file://$(echo "$work/lap.html" | sed 's/ /%20/g')"
browse() { # browse OUTPUT_FILE QUERY [chromium options...]
    out=$1
    query=$2
    shift 2
    "$chromium" --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update \
        --disable-dev-shm-usage \
        --disable-sync --no-first-run --user-data-dir="$work/profile" --enable-logging=stderr --v=0 \
        --window-size=960,540 --virtual-time-budget=5000 "$@" "$url?$query" >"$out" 2>"$out.log" ||
        fail "chromium failed: $(cat "$out.log")"
    if grep -q "CONSOLE" "$out.log"; then fail "console output: $(grep CONSOLE "$out.log")"; fi
}
browse "$work/dom.html" "t=$t&paused=1&zoom=0.5&probe=$probes&laps=$t;59&test=play" --dump-dom
report=$(sed -n '/<pre id="kerb-test">/,/<\/pre>/p' "$work/dom.html" | sed 's/<pre id="kerb-test">//')
echo "$report"
echo "$report" | grep -q '^done' || fail "the page did not finish its checks"
echo "$report" | grep -q "^time $t\$" || fail "the page is not at t = $t s"
echo "$report" | grep -q '^errors 0$' || fail "the page reported errors: $(grep -A5 kerb-errors "$work/dom.html")"

# The car's colour as the page's data gives it, in decimal.
hex=$(grep -o '"colour":"#[0-9a-f]*"' "$work/lap.html" | head -n 1 | sed 's/.*#//; s/"//')
[ ${#hex} -eq 6 ] || fail "no car colour in the page"
r=$(printf '%d' "0x$(echo "$hex" | cut -c1-2)")
g=$(printf '%d' "0x$(echo "$hex" | cut -c3-4)")
b=$(printf '%d' "0x$(echo "$hex" | cut -c5-6)")
echo "car colour $r,$g,$b"
# Each probe's distance from the car's colour: the largest channel difference.
distances=$(echo "$report" | awk -v r="$r" -v g="$g" -v b="$b" '$1 == "probe" {
    if ($4 == "outside") { print "outside"; next }
    split($4, p, ","); d = p[1] - r; if (d < 0) d = -d
    e = p[2] - g; if (e < 0) e = -e; if (e > d) d = e
    e = p[3] - b; if (e < 0) e = -e; if (e > d) d = e
    print d }' | tr '\n' ' ')
echo "distances from the car's colour (centre, 1.6 m ahead, 2.8 m ahead, 20 m aside): $distances"
case "$distances" in *outside*) fail "a probe fell outside the canvas" ;; esac
set -- $distances
[ $# -eq 4 ] || fail "expected 4 probes"
[ "$1" -le 3 ] || fail "the pixel at the car's position is not the car's colour"
[ "$2" -le 3 ] || fail "the pixel 1.6 m ahead of the centre is not the car's colour"
[ "$3" -gt 40 ] || fail "the pixel 2.8 m ahead of the centre (past the body) is the car's colour"
[ "$4" -gt 40 ] || fail "the pixel 20 m from the car is the car's colour"

# Laps: kerb-replay's lap timer printed "lap 1  TIME s, t = START to END s".
lap_line=$(grep '^lap 1 ' "$work/replay.txt" || true)
[ -n "$lap_line" ] || fail "kerb-replay timed no lap: $(cat "$work/replay.txt")"
echo "timer: $lap_line"
lap_time=$(echo "$lap_line" | awk '{ print $3 }')
lap_start=$(echo "$lap_line" | awk '{ print $7 }')
best=$(awk '$1 == "laps" { print $4 }' "$work/replay.txt")
[ -n "$best" ] || fail "kerb-replay printed no best lap"
# The page's "lap T RUNNING NUMBER CURRENT LAST BEST SPLITS..." lines.
at_t=$(echo "$report" | awk -v t="$t" '$1 == "lap" && $2 == t')
at_59=$(echo "$report" | awk '$1 == "lap" && $2 == 59')
echo "page at $t s: $at_t; at 59 s: $at_59"
echo "$at_t" | awk -v t="$t" -v s="$lap_start" '{ d = $5 - (t - s); if (d < 0) d = -d; exit !($3 == 1 && $4 == 1 && d < 1e-6) }' ||
    fail "the page's current lap at $t s is not $t - $lap_start s"
echo "$at_59" | awk -v l="$lap_time" -v b="$best" '{ d = $6 - l; if (d < 0) d = -d; e = $7 - b; if (e < 0) e = -e
    exit !($4 == 2 && d < 1e-6 && e < 1e-6) }' || fail "the page's last and best laps at 59 s are not $lap_time s"
clock=$(awk -v t="$t" -v s="$lap_start" 'BEGIN { ms = int((t - s) * 1000 + 0.5); m = int(ms / 60000)
    printf "%d:%06.3f", m, (ms - m * 60000) / 1000 }')
echo "$report" | grep -q "^hud-lap $clock\$" || fail "the lap clock does not show $clock"

# Play: the time 1 s (of the browser's virtual time) after pressing play.
played=$(echo "$report" | awk '$1 == "played" { print ($3 > $2 + 0.5) ? "advanced" : "stuck" }')
[ "$played" = advanced ] || fail "pressing play did not advance time"

# The start/finish line: the line's first point and its heading to the next,
# from the track file's [line].
sf=$(awk '/^\[/ { in_line = ($0 == "[line]") } in_line && /^points = / {
    sub(/^points = /, ""); split($0, p, /[ ,]+/); h = atan2(p[6] - p[2], p[5] - p[1]); c = cos(h); s = sin(h)
    printf "%.4f,%.4f;%.4f,%.4f", p[1] - 3 * s, p[2] + 3 * c, p[1] - 3 * c - 3 * s, p[2] - 3 * s + 3 * c; exit }' \
    "$source_dir/assets/tracks/kerb_ring.ini")
[ -n "$sf" ] || fail "no [line] in the track file"
browse "$work/start.html" "t=0&paused=1&zoom=0.5&probe=$sf" --dump-dom
start_report=$(sed -n '/<pre id="kerb-test">/,/<\/pre>/p' "$work/start.html")
echo "$start_report" | grep '^probe'
white=$(echo "$start_report" | awk '$1 == "probe" {
    if ($4 == "outside") { print "outside"; next }
    split($4, p, ","); d = 0; for (i = 1; i <= 3; i++) if (255 - p[i] > d) d = 255 - p[i]; print d }' | tr '\n' ' ')
echo "distances from white (on the start/finish, 3 m before it): $white"
set -- $white
[ $# -eq 2 ] || fail "expected 2 start/finish probes"
[ "$1" != outside ] && [ "$2" != outside ] || fail "a start/finish probe fell outside the canvas"
[ "$1" -le 3 ] || fail "the start/finish line is not drawn white"
[ "$2" -gt 40 ] || fail "the pixel 3 m before the start/finish is white"

browse "$work/screenshot.txt" "t=38.6&paused=1&zoom=1.4" --screenshot="$work/viewer.png"
[ "$(head -c 4 "$work/viewer.png" | tail -c 3)" = PNG ] || fail "no screenshot"
echo "screenshot: $work/viewer.png"
