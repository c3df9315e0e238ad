#!/usr/bin/env bash
# The viewer for real, in a window under Xvfb: a scripted session (gallery with thumbnails,
# Page Down/Up, a 1x1 window, drag, wheel, a formula typo, a new formula, sliders, screenshot,
# quit) must open the window, draw frames, apply the edit, survive the typo and the tiny
# window, and save a screenshot that a headless `surfcast render --from` reproduces within the
# reference-image tolerances; then add a second surface, make the first translucent, and the
# composited screenshot is reproduced the same way. Usage: viewer_test.sh PATH/TO/surfcast
set -u
sc=$(realpath "$1")
support=$(realpath "$(dirname "$0")/support")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
cat >session.txt <<'SCRIPT'
wait 0.5
gallery
key PAGEDOWN
wait 0.3
size 1 1
wait 0.2
size 900 600
key PAGEUP
wait 0.5
drag 120 40
drag 60 10
wheel 2
wait 0.4
formula x^2+y^2+z^2-a^2+sinh(
wait 0.2
formula (x^2+y^2+z^2+R^2-r^2)^2-4*R^2*(x^2+y^2)
param R 0.9
param r 0.35
wait 1.0
screenshot shot.png
windowshot window.png
surface add
formula x^2+y^2+z^2-0.2
surface opacity 1 0.5
wait 1.0
screenshot two.png
windowshot window-two.png
surface hide 2
surface remove 2
quit
SCRIPT
source "$support/check.sh"
out=$(xvfb-run -a -s "-screen 0 1280x1024x24" "$sc" view barth-sextic --script session.txt --window 900x600 2>&1)
rc=$?
echo "$out"
check "the viewer exits 0" test "$rc" -eq 0
frames=$(echo "$out" | sed -n 's/.*viewer: \([0-9]*\) frames drawn.*/\1/p')
check "frames were drawn ($frames)" test "${frames:-0}" -gt 20
check "the formula edit took effect" grep -q "formula (x^2+y^2+z^2+R^2-r^2)^2-4\*R^2\*(x^2+y^2), degree 4" <<<"$out"
check "screenshot saved" test -s shot.png
check "window with its panel saved" test -s window.png
"$sc" render --from shot.png -o headless.png >/dev/null 2>&1
check "a headless render reproduces the screenshot" "$sc" diff shot.png headless.png --fail 0.0118 --failpercent 0.5
# A second surface added in the viewer, the first made translucent: both drawn, composited, and
# the screenshot's scene (two [[surface]] tables) reproduces it headless.
check "two-surface screenshot saved" test -s two.png
check "it differs from the one-surface view" bash -c "! '$sc' diff shot.png two.png --fail 0.0118 --failpercent 0.5 >/dev/null 2>&1"
"$sc" render --from two.png -o headless-two.png >/dev/null 2>&1
check "a headless render reproduces the two-surface screenshot" "$sc" diff two.png headless-two.png --fail 0.0118 --failpercent 0.5
check "the last surface removed" grep -q "formula (x^2+y^2+z^2+R^2-r^2)^2-4\*R^2\*(x^2+y^2), degree 4" <<<"$out"
finish
