#!/usr/bin/env bash
# Singular's surfer() through the surfer command Surfcast installs (src/compat/surfer), in a
# window under Xvfb: Singular writes the surface as a .jsurf without an extension to
# /tmp/surferPID and runs `surfer FILE`, waiting for the window to close. The viewer opens the
# file (its kind told by its content), draws it, and returns; surfer() returns without an
# error. Needs singular and xvfb-run (scripts/test installs them); without them it fails.
# Usage: surfer_test.sh PATH/TO/surfcast PATH/TO/src/compat
set -u
sc=$(realpath "$1")
compat=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
support=$(cd "$(dirname "$0")/support" && pwd)
source "$support/check.sh"
for tool in Singular xvfb-run; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is not installed (scripts/test installs it)" >&2; exit 1; }
done
# The surfer on PATH: compat/surfer, with a viewer script that keeps a windowshot and closes
# the window (what a user does by hand).
printf 'wait 1.0\nwindowshot %s/window.png\nquit\n' "$tmp" >"$tmp/close.txt"
mkdir -p "$tmp/bin"
printf '#!/bin/sh\nprintf "%%s\\n" "$@" >"%s/args"\ncp "$1" "%s/file.jsurf"\nexec "%s/surfer" --script "%s/close.txt" --window 400x300 "$@" >"%s/viewer.out" 2>&1\n' \
  "$tmp" "$tmp" "$compat" "$tmp" "$tmp" >"$tmp/bin/surfer"
chmod +x "$tmp/bin/surfer"
cat >"$tmp/surfer.sing" <<'SING'
LIB "surf.lib";
ring r = 0, (x,y,z), dp;
poly f = x^2+y^2+z^2-1/2;
surfer(f);
quit;
SING
(cd "$tmp" && PATH="$tmp/bin:$PATH" SURFCAST="$sc" timeout 120 xvfb-run -a -s "-screen 0 1280x1024x24" \
  Singular -q surfer.sing >"$tmp/singular.out" 2>&1)
check "Singular's surfer() returned without an error: $(head -c 300 "$tmp/singular.out")" \
  sh -c "! grep -q 'failed\|error' '$tmp/singular.out'"
check "surfer ran on a file without an extension: $(cat "$tmp/args" 2>/dev/null)" grep -q "^/tmp/surfer[0-9]*$" "$tmp/args"
check "the viewer drew its window" test -s "$tmp/window.png"
# The window shows the sphere: a headless render of the same file has the surface's colours.
"$sc" render "$tmp/file.jsurf" --size 64x64 -o "$tmp/headless.png" >"$tmp/render.out" 2>&1
check "the .jsurf renders headless too: $(head -c 300 "$tmp/render.out")" test -s "$tmp/headless.png"
echo "viewer: $(cat "$tmp/viewer.out")"
check "the viewer drew frames of the file's surface" grep -q "frames drawn, .*formula x^2+y^2+z^2-1/2, degree 2" "$tmp/viewer.out"
finish
