#!/usr/bin/env bash
# Zoomed in to 10^-7 of the clip radius and back, in the viewer under Xvfb, toward the surface
# under the cursor: a quartic with a node at the origin (the clip ball's centre), the camera
# looking past it (the node off the view's centre), the wheel at the node's pixel in steps of
# 10 (each re-picks the point under the cursor), 160 steps in (the ball 0.9^160 = 4.8e-8 of its
# radius), then 160 out. The deep screenshot keeps the deep view in its metadata (a ball of
# 6.7e-8), draws the surface (a zoom about the ball's centre, as before, leaves the view empty:
# the node is not on its axis), and matches the CPU renderer's picture of that view (`render
# --from --renderer cpu`, the suite's screenshot tolerances); back out, the picture is the first
# one again. Usage: viewer_zoom_test.sh PATH/TO/surfcast
set -u
sc=$(realpath "$1")
support=$(realpath "$(dirname "$0")/support")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
# The view is the window less the panel (340 px): 560 x 600. The node's pixel in it, by the
# frustum map's projection (core/frustum.h: u right, v down, 30 degrees high).
eye=1.9,1.3,2.6 target=0.3,0.2,0.1
at=$(python3 - "$eye" "$target" <<'PY'
import math, sys
e = [float(c) for c in sys.argv[1].split(",")]; t = [float(c) for c in sys.argv[2].split(",")]
sub = lambda a, b: [a[i] - b[i] for i in range(3)]
dot = lambda a, b: sum(a[i] * b[i] for i in range(3))
cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
unit = lambda a: [c / math.sqrt(dot(a, a)) for c in a]
f = unit(sub(t, e)); r = unit(cross(f, [0, 1, 0])); u = cross(r, f)
d = sub([0, 0, 0], e); half = math.tan(math.radians(15)); w, h = 560, 600
x = dot(d, r) / (dot(d, f) * half * w / h); y = dot(d, u) / (dot(d, f) * half)
print(f"{(x + 1) / 2 * w:.6f} {(1 - y) / 2 * h:.6f}")
PY
)
{
  echo "wait 1.0"
  echo "screenshot start.png"
  for _ in $(seq 16); do echo "wheel 10 $at"; done
  echo "wait 1.5"
  echo "screenshot deep.png"
  echo "windowshot deep-window.png"
  for _ in $(seq 16); do echo "wheel -10 $at"; done
  echo "wait 1.5"
  echo "screenshot back.png"
  echo "quit"
} >zoom.txt
source "$support/check.sh"
out=$(xvfb-run -a -s "-screen 0 1280x1024x24" "$sc" view --formula '(x^2+y^2+z^2)^2-(x^2+0.5*y^2-z^2)' \
  --clip sphere:1.4 --eye "$eye" --target "$target" --script zoom.txt --window 900x600 2>&1)
rc=$?
echo "$out"
check "the viewer exits 0" test "$rc" -eq 0
check "the screenshots were saved" test -s start.png -a -s deep.png -a -s back.png -a -s deep-window.png
check "the deep view's ball is 6.7e-8 (metadata)" grep -aq "radius = 6.68235503" deep.png
check "the deep view is not the first one" bash -c "! '$sc' diff start.png deep.png --fail 0.0118 --failpercent 0.5 >/dev/null 2>&1"
# The deep view turned away from its ball: the background alone.
"$sc" render --from deep.png --target 5,5,5 --renderer cpu -o empty.png >/dev/null 2>&1
check "the background image rendered" test -s empty.png
check "the deep view draws the surface" bash -c "! '$sc' diff deep.png empty.png --fail 0.0118 --failpercent 0.5 >/dev/null 2>&1"
"$sc" render --from deep.png --renderer cpu -o deep-cpu.png >/dev/null 2>&1
check "the deep view matches the CPU renderer" "$sc" diff deep.png deep-cpu.png --fail 0.0118 --failpercent 0.5
"$sc" render --from start.png --renderer cpu -o start-cpu.png >/dev/null 2>&1
check "the first view matches the CPU renderer" "$sc" diff start.png start-cpu.png --fail 0.0118 --failpercent 0.5
check "zoomed back out, the first view again" "$sc" diff start.png back.png --fail 0.0118 --failpercent 0.5
finish
