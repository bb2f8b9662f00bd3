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
browse "$work/dom.html" "t=$t&paused=1&zoom=0.5&probe=$probes&test=play" --dump-dom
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

# Play: the time 1 s (of the browser's virtual time) after pressing play.
played=$(echo "$report" | awk '$1 == "played" { print ($3 > $2 + 0.5) ? "advanced" : "stuck" }')
[ "$played" = advanced ] || fail "pressing play did not advance time"

browse "$work/screenshot.txt" "t=38.6&paused=1&zoom=1.4" --screenshot="$work/viewer.png"
[ "$(head -c 4 "$work/viewer.png" | tail -c 3)" = PNG ] || fail "no screenshot"
echo "screenshot: $work/viewer.png"
