#!/usr/bin/env bash
# Bad input in the viewer (issue: every bad input answered): each row of the README's table
# that the viewer can receive is fed to it in a real window under Xvfb. Each must show its
# message (the panel's message line, echoed on stdout as "viewer: ..."), keep the viewer
# running and keep the last good surface on screen: a screenshot taken after all of them is
# pixel-identical to one taken before. Usage: viewer_bad_input_test.sh PATH/TO/surfcast
set -u
sc=$(realpath "$1")
support=$(realpath "$(dirname "$0")/support")
data=$(realpath "$(dirname "$0")/data")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
printf 'name = "broken"\nformula = "x^2+y^2+z^2-1\n' >syntax.toml
printf 'name = "typed"\nformula = 42\n' >type.toml
printf 'name = "unknown"\nformula = "x^2+y^2+z^2-1"\ncolour = "red"\n' >key.toml
printf 'name = "high"\nformula = "x^41+y^2+z^2-1"\n' >degree.toml
cat >session.txt <<SCRIPT
wait 1.0
screenshot before.png
formula x^2+y^2+z^2-1+sinh(x)
formula x^2+y^2+(z-1
formula x^2+y^2+z^2-
formula x^0.5+y^2+z^2-1
formula 1/x+y^2
formula
formula 0*x
formula x^41+y^2+z^2-1
formula x^33+y^2+z^2-1
param R nan
param R 1e999
range R 2 1
range r nan 1
load missing.toml
load syntax.toml
load type.toml
load key.toml
load degree.toml
load $data/malformed.jsurf
param nosuch 1
save nosuchfolder/scene.toml
screenshot nosuchfolder/shot.png
screenshot shot.txt
wait 1.0
screenshot after.png
quit
SCRIPT
source "$support/check.sh"
shows() { grep -qF -- "$2" <<<"$out" || { echo "  missing: $2" >&2; return 1; }; }
out=$(xvfb-run -a -s "-screen 0 1280x1024x24" "$sc" view torus --script session.txt --window 700x500 2>&1)
rc=$?
echo "$out"
check "the viewer kept running and exits 0" test "$rc" -eq 0
check "the torus stayed the scene" shows x "formula (x^2+y^2+z^2+R^2-r^2)^2-4*R^2*(x^2+y^2), degree 4"
check "unknown function" shows x "formula error: formula:1:"
check "unknown function named" shows x "sinh"
check "unbalanced parenthesis" shows x "formula error: formula:1:"
check "non-integer power" shows x "0.5"
check "degree above 40" shows x "degree 41 exceeds"
check "identically zero" shows x "formula error"
check "NaN parameter" shows x "parameter R = nan is not a finite number: kept 0.9"
check "infinite parameter" shows x "parameter R = inf is not a finite number: kept 0.9"
check "empty range" shows x "range of R [2, 1]: needs finite MIN < MAX"
check "NaN range" shows x "range of r [nan, 1]: needs finite MIN < MAX"
check "missing scene file" shows x "scene file missing.toml does not exist: check the path"
check "scene syntax error with line" shows x "syntax.toml:"
check "scene type error with line" shows x "type.toml:2"
check "scene unknown key with line" shows x "key.toml:3"
check "scene degree above the limit" shows x "degree.toml: formula:1:1: degree 41 exceeds"
check "degree above this driver's limit" shows x "is above what this GL driver draws"
check "malformed jsurf with line" shows x "malformed.jsurf:"
check "unknown parameter" shows x "no parameter 'nosuch' in this formula (it has: R, r)"
check "missing folder for the scene" shows x "output folder nosuchfolder does not exist"
check "unknown image format" shows x "unknown image format"
check "no partial files" test ! -e nosuchfolder -a ! -e shot.txt
check "screenshots saved" test -s before.png -a -s after.png
check "the last good surface stayed on screen" "$sc" diff before.png after.png --fail 0 --failpercent 0

# An animation that reaches a value the formula refuses (a = 0: identically zero, as the bounce
# clamps to the range's end): it pauses there, saying so once, the last good surface kept.
cat >animate.txt <<SCRIPT
formula a*(x^2+y^2+z^2-1)
range a 0 1
param a 0.99
key SPACE
wait 5.0
quit
SCRIPT
out=$(xvfb-run -a -s "-screen 0 1280x1024x24" "$sc" view sphere --script animate.txt --window 400x300 2>&1)
rc=$?
echo "$out"
check "the animated viewer exits 0" test "$rc" -eq 0
check "the refused value is named" shows x "parameter a = 0: formula:1:1: formula is identically zero"
check "the animation paused once" test "$(grep -c "animation paused at a = " <<<"$out")" -eq 1
finish
