#!/usr/bin/env bash
# Bad input in the viewer (issue: every bad input answered): each row of docs/errors.md's table
# that the viewer can receive is fed to it in a real window under Xvfb. Each must show its
# message (the panel's message line, echoed on stdout as "viewer: ..."), keep the viewer
# running and keep the last good surface on screen: a screenshot taken after all of them is
# pixel-identical to one taken before. Usage: viewer_bad_input_test.sh PATH/TO/surfcast
# (VIEWER_LOG=FILE keeps the first session's output there.)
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
screenshot nosuchshots/shot.png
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
# Each input's own message, in full, so that no check can be met by another input's error.
check "unknown function" shows x "formula error: formula:1:15: unknown function 'sinh' (known: sqrt sin cos tan exp log abs)"
check "unbalanced parenthesis" shows x "formula error: formula:1:9: unbalanced '(': missing ')'"
check "trailing operator" shows x "formula error: formula:1:13: missing operand at the end of the formula"
check "non-integer power" shows x "formula error: formula:1:3: exponent 0.5 on an expression in x, y or z"
check "division by a variable" shows x "formula error: formula:1:3: division by an expression in x, y or z is not a polynomial"
check "empty formula" shows x "formula error: formula:1:1: empty formula: type a polynomial in x, y, z"
check "identically zero" shows x "formula error: formula:1:1: formula is identically zero"
check "degree above 40" shows x "formula error: formula:1:1: degree 41 exceeds Surfcast's limit of 40"
check "NaN parameter" shows x "parameter R = nan is not a finite number: kept 0.9"
check "infinite parameter" shows x "parameter R = inf is not a finite number: kept 0.9"
check "empty range" shows x "range of R [2, 1]: needs finite MIN < MAX; kept [0, 1.3]"
check "NaN range" shows x "range of r [nan, 1]: needs finite MIN < MAX; kept [0, 1]"
check "missing scene file" shows x "kept the last good surface: scene file missing.toml does not exist: check the path"
check "scene syntax error with line" shows x "kept the last good surface: syntax.toml:2: "
check "scene type error with line" shows x "kept the last good surface: type.toml:2: formula must be a string"
check "scene unknown key with line" shows x "kept the last good surface: key.toml:3: unknown key 'colour'"
check "scene degree above the limit" shows x "kept the last good surface: degree.toml:2: formula:1:1: degree 41 exceeds"
check "malformed jsurf with line" shows x "kept the last good surface: $data/malformed.jsurf:3: rotation_matrix needs 16 numbers"
check "unknown parameter" shows x "no parameter 'nosuch' in this formula (it has: R, r)"
check "missing folder for the scene" shows x "output folder nosuchfolder does not exist: create it"
check "missing folder for a screenshot" shows x "output folder nosuchshots does not exist: create it"
check "unknown image format" shows x "output shot.txt: unknown image format '.txt': use .png or .exr"
echo "$out" >"${VIEWER_LOG:-/dev/null}"
check "no partial files" test ! -e nosuchfolder -a ! -e nosuchshots -a ! -e shot.txt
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
