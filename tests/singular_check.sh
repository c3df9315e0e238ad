#!/usr/bin/env bash
# surfcast singular against an independent computation: Debian's Singular solves the ideal
# (f, f_x, f_y, f_z) exactly (its radical's standard basis, then solve.lib's triangular sets),
# and its real solutions inside the clip ball must be Surfcast's points, no more and no fewer,
# each within 1e-10 (measured: 6e-16 at most, cusps and D4 points included; Singular prints
# 20 digits). Surfaces with rational coefficients (the decimals in their
# formulas are exact fractions), of every kind: nodes, an isolated point, cusps, D4 points.
# Also the gallery's counts for the record surfaces, which Singular cannot solve in CI's time.
# Usage: singular_check.sh PATH/TO/surfcast (needs Singular: scripts/bootstrap.sh installs it)
set -u
sc=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
support=$(cd "$(dirname "$0")/support" && pwd)
source "$support/check.sh"
source "$support/expect.sh"
command -v Singular >/dev/null || { echo "FAIL: Singular is not installed (scripts/bootstrap.sh installs it)" >&2; exit 1; }

# compare NAME FORMULA RADIUS: Surfcast's --json against Singular's real solutions.
compare() {
  local name=$1 formula=$2 radius=$3
  "$sc" singular --formula "$formula" --clip "sphere:$radius" --json >"$tmp/$name.json" 2>"$tmp/$name.err"
  python3 - "$formula" >"$tmp/$name.sing" <<'EOF'
import re, sys
# Singular's char-0 ring reads no decimals: 1.25 -> (125/100), exactly.
def fraction(m):
    whole, frac = m.group(1) or "0", m.group(2)
    return "(%s%s/1%s)" % (whole, frac, "0" * len(frac))
f = re.sub(r"(\d*)\.(\d+)", fraction, sys.argv[1])
print('LIB "solve.lib"; LIB "primdec.lib";')
print("ring r = 0, (x, y, z), dp;")
print("poly f = %s;" % f)
print("ideal j = std(radical(ideal(f, diff(f, x), diff(f, y), diff(f, z))));")
print('if (dim(j) != 0) { "not zero-dimensional"; quit; }')
print('def R = solve(j, 30, 0, "nodisplay"); setring R;')
print('int i; for (i = 1; i <= size(SOL); i++) { "sol", SOL[i][1], SOL[i][2], SOL[i][3]; }')
print("quit;")
EOF
  timeout 120 Singular -q "$tmp/$name.sing" >"$tmp/$name.out" 2>&1
  check "$name: Surfcast's points are Singular's real solutions in the ball of radius $radius" \
    python3 - "$tmp/$name.json" "$tmp/$name.out" "$radius" <<'EOF'
import json, math, sys
d = json.load(open(sys.argv[1]))
radius = float(sys.argv[3])
real = []
for line in open(sys.argv[2]):
    words = line.split()
    if words[:1] != ["sol"]:
        continue
    if any("I" in w for w in words[1:]):  # a complex solution: (a+I*b)
        continue
    p = [float(w) for w in words[1:4]]
    if math.dist(p, (0, 0, 0)) <= radius:
        real.append(p)
points = d["points"]
assert d["complete"] and d["curves"] == [], d
if len(real) != len(points):
    sys.exit("Singular has %d real solutions in the ball, Surfcast %d points" % (len(real), len(points)))
worst = 0.0
for q in real:
    near = min(points, key=lambda p: math.dist(q, (p["x"], p["y"], p["z"])))
    gap = math.dist(q, (near["x"], near["y"], near["z"]))
    allowed = 1e-10
    worst = max(worst, gap)
    if gap > allowed:
        sys.exit("Singular's %s: Surfcast's nearest point is %.3g away (%s)" % (q, gap, near["kind"]))
print(len(real), "points agree, the farthest %.2g away" % worst)
EOF
}

compare cayley "x^2+y^2+z^2+2*x*y*z-1" 3.479
compare ding-dong "x^2+y^2+z^3-z^2" 1.995
compare isolated "x^2+y^2+z^2-z^3" 0.5
compare chmutov-octic "x^8+y^8+z^8-2*x^6-2*y^6-2*z^6+1.25*x^4+1.25*y^4+1.25*z^4-0.25*x^2-0.25*y^2-0.25*z^2+0.03125" 1.88
compare zitrus "1.2*x^2+1.2*z^2-5*(y+0.5)^3*(0.5-y)^3" 0.759
compare quintic-15-cusps "x^5-10*x^3*y^2+5*x*y^4-3*z^5-5*x^4-10*x^2*y^2-5*y^4+10*z^3+20*x^2+20*y^2-15*z-24" 5.184
compare nonic-27d4-3a1 \
  "x^9+y^9+z^9-2.25*x^7-2.25*y^7-2.25*z^7+1.6875*x^5+1.6875*y^5+1.6875*z^5-0.421875*x^3-0.421875*y^3-0.421875*z^3-0.015625" \
  1.9231

# Refined: every node proven within 1e-12 of the clip radius. Endrass's and Labs's need the
# tape's certified double-double gradient (SingularOptions::tape): from the expansion alone,
# 16 and 45 of them were proven only within 1e-10.
for want in "barth-sextic 50 2.188" "endrass-octic 128 3.941" "labs-septic 99 9.55"; do
  set -- $want
  check "$1: each of its $2 nodes' boxes reaches at most 1e-12 of the clip radius ($3) from it" \
    bash -c "'$sc' singular $1 --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
assert len(d[\"points\"]) == $2
for p in d[\"points\"]:
    lo, hi = p[\"box\"]
    assert all(max(p[c] - lo[i], hi[i] - p[c]) <= 1e-12 * $3 for i, c in enumerate(\"xyz\")), p
'"
done

# render --singular: Cayley's four nodes marked on the picture, three in front (red discs) and
# one behind the surface (a ring: its centre keeps the surface's colour); the count in the
# image's metadata.
expect 0 "4 singular points: 4 nodes, 0 isolated, 0 cusps, 0 degenerate; 4 proven, 0 undecided; 0 curves (4 in the picture: 3 visible, 1 hidden)" \
  render cayley-cubic --singular --size 200x200 -o "$tmp/marked.png"
expect 0 "$tmp/plain.png" render cayley-cubic --size 200x200 -o "$tmp/plain.png"
check "render --singular: the count in the metadata" grep -aq "surfcast:singular.4 singular points: 4 nodes" "$tmp/marked.png"
check "render --singular: 3 red discs and 1 ring where the marks are" bash -c "python3 '$support/marks.py' '$tmp/marked.png' '$tmp/plain.png' | grep -qx 'marks 4 discs 3 rings 1'"

# The record surfaces inside their gallery clip volumes (docs/singular.md has why each count
# is what it is): every point proven, none undecided.
for want in "barth-sextic 50" "togliatti-quintic 31" "kummer-quartic 16" "labs-septic 99" "endrass-octic 128" \
  "sarti-dodecic 440"; do
  set -- $want
  expect 0 "$2 singular points: $2 nodes, 0 isolated, 0 cusps, 0 degenerate; $2 proven, 0 undecided; 0 curves" singular "$1"
done
finish
