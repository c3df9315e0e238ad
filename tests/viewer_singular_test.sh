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
# 1 ring whose centre keeps the surface's colour (within 8 steps: the window's picture passes
# through ImGui's textured quad).
check "3 discs and 1 ring on the view" bash -c "python3 '$support/marks.py' marked.png plain.png 340 8 | grep -qx 'marks 4 discs 3 rings 1'"
finish
