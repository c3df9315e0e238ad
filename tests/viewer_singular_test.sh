#!/usr/bin/env bash
# The viewer's singular points under Xvfb: the panel's toggle (script: singular on|off|wait)
# searches in a thread and marks Cayley's four nodes on the view (3 discs, 1 ring behind the
# surface, as render --singular draws them); a parameter moved by a script, as a slider moves
# it, restarts the search and the count follows the surface (a cone's node, then none).
# Usage: viewer_singular_test.sh PATH/TO/surfcast
set -u
sc=$(realpath "$1")
support=$(realpath "$(dirname "$0")/support")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
cat >session.txt <<'SCRIPT'
key F
wait 0.5
singular on
singular wait
wait 1.0
windowshot marked.png
singular off
wait 1.0
windowshot plain.png
formula x^2+y^2-z^2+a
param a 0
singular on
singular wait
param a 0.5
wait 0.5
singular wait
quit
SCRIPT
source "$support/check.sh"
out=$(xvfb-run -a -s "-screen 0 1280x1024x24" "$sc" view cayley-cubic --script session.txt --window 700x500 2>&1)
rc=$?
echo "$out"
check "the viewer exits 0" test "$rc" -eq 0
check "the panel's count for Cayley's cubic" grep -q "4 singular points: 4 nodes, 0 isolated, 0 cusps, 0 degenerate; 4 proven" <<<"$out"
check "the count follows the parameter: a cone's node at a = 0" grep -q "1 singular points: 1 nodes" <<<"$out"
check "then none at a = 0.5 (a hyperboloid)" grep -q "0 singular points: 0 nodes" <<<"$out"
check "windowshots saved" test -s marked.png -a -s plain.png
# The marks: 4 sets of changed pixels right of the panel (340 pixels), 3 with a red centre and
# 1 ring whose centre keeps the surface's colour.
check "3 discs and 1 ring on the view" python3 - "$support" marked.png plain.png <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from pixels import pixels_of
w, h, marked = pixels_of(sys.argv[2])
_, _, plain = pixels_of(sys.argv[3])
ink = {(i % w, i // w) for i, (p, q) in enumerate(zip(marked, plain))
       if i % w >= 340 and any(abs(p[c] - q[c]) > 40 for c in range(3))}
marks = []
while ink:
    stack, group = [ink.pop()], []
    while stack:
        x, y = stack.pop()
        group.append((x, y))
        for n in [(x + dx, y + dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]:
            if n in ink:
                ink.remove(n)
                stack.append(n)
    marks.append(group)
assert len(marks) == 4, "%d marks" % len(marks)
discs = rings = 0
for group in marks:
    cx = round(sum(x for x, _ in group) / len(group))
    cy = round(sum(y for _, y in group) / len(group))
    r, g, b = marked[cy * w + cx]
    if r > 200 and g < 80 and b < 80:
        discs += 1
    elif all(abs(marked[cy * w + cx][c] - plain[cy * w + cx][c]) <= 8 for c in range(3)):
        rings += 1
assert (discs, rings) == (3, 1), (discs, rings)
PY
finish
