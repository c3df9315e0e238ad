#!/usr/bin/env bash
# The surfcast command line: exit codes, one-line messages, output files, no partial files.
# Usage: cli_test.sh PATH/TO/surfcast
set -u
sc=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
support=$(cd "$(dirname "$0")/support" && pwd)
source "$support/check.sh"
source "$support/expect.sh"

# Success: the default surface and a typed formula, PNG and EXR.
expect 0 "$tmp/barth.png" render barth-sextic --size 64x48 -o "$tmp/barth.png"
check "png written" test -s "$tmp/barth.png"
expect 0 "$tmp/s.exr" render --formula "x^2+y^2+z^2-a" --param a=0.8 --size 32x32 -o "$tmp/s.exr"
check "exr written" test -s "$tmp/s.exr"
expect 0 "$tmp/o.png" render torus --ortho 3 --clip box:1.4 --eye 0,0,5 --aa 2 --size 40x40 -o "$tmp/o.png"
expect 0 "degree 6" render barth-sextic --size 16x16 -v -o "$tmp/v.png"
expect 0 "barth-sextic" list
expect 0 "Usage" render --help
expect 0 "Usage" bench --help
expect 0 "surfcast 0.1.0" --version
expect 0 "build: GL=" --version -v
check "--version -v names the renderer" grep -q "^renderer: " "$tmp/out"
expect 2 "a command is required: render, view"  # no arguments at all
check "no temporary files left" test -z "$(ls -A "$tmp" | grep -F .tmp)"

# Bad input: exit 2, one line naming what and where.
expect 2 "formula:1:5: unknown function 'sinh'" render --formula "x^2+sinh(x)" -o "$tmp/bad.png"
expect 2 "parameter a without a value" render --formula "x^2-a" -o "$tmp/bad.png"
expect 2 "no gallery surface named 'barth-sextik'; closest: barth-sextic" render barth-sextik -o "$tmp/bad.png"
expect 2 "--size '100000x100000'" render --size 100000x100000 -o "$tmp/bad.png"
expect 2 "--size '0x10'" render --size 0x10 -o "$tmp/bad.png"
expect 2 "--param 'a=nan'" render --param a=nan -o "$tmp/bad.png"
expect 2 "--clip 'cone:1'" render --clip cone:1 -o "$tmp/bad.png"
expect 2 "up vector is parallel" render --formula "x^2+y^2+z^2-1" --eye 0,5,0 --target 0,0,0 -o "$tmp/bad.png"
expect 2 "limit of 40" render --formula "x^41+y" -o "$tmp/bad.png"
expect 2 "formula:1:1: empty formula" render --formula "" -o "$tmp/bad.png"
expect 2 "give one of a gallery name, --formula" render sphere --formula "" -o "$tmp/bad.png"
expect 2 "see surfcast --help" render --no-such-flag
expect 2 "see surfcast --help" frobnicate
printf 'formula = "x^2+y^2+z^2-1"\ncolour = 3\n' >"$tmp/bad.toml"
expect 2 "bad.toml:2: unknown key 'colour'" render --scene "$tmp/bad.toml" -o "$tmp/bad.png"
# Several surfaces and opacity: 0 or more than 9 surfaces, an opacity outside 0..1, --layers 0
# and a mismatched --opacity count, each one line and exit 2.
f=(--formula "x^2+y^2+z^2-1")
expect 2 "10 --formula options: a scene holds at most 9 surfaces" render "${f[@]}" "${f[@]}" "${f[@]}" "${f[@]}" "${f[@]}" \
  "${f[@]}" "${f[@]}" "${f[@]}" "${f[@]}" "${f[@]}" -o "$tmp/bad.png"
expect 2 "--opacity 1.5: must be in 0..1" render "${f[@]}" --opacity 1.5 -o "$tmp/bad.png"
expect 2 "--opacity -0.25: must be in 0..1" render "${f[@]}" --opacity -0.25 -o "$tmp/bad.png"
expect 2 "--layers: Value 0 not in range 1 to 16" render "${f[@]}" --layers 0 -o "$tmp/bad.png"
expect 2 "3 --opacity values for 2 surfaces: give one for all or one per surface" render "${f[@]}" \
  --formula "z" --opacity 0.5 --opacity 0.5 --opacity 0.5 -o "$tmp/bad.png"
printf 'surface = []\n' >"$tmp/nosurface.toml"
expect 2 "nosurface.toml:1: surface must be an array of tables" render --scene "$tmp/nosurface.toml" -o "$tmp/bad.png"
expect 2 "surface 1 (the second): formula:1:3: " render "${f[@]}" --formula "z+" -o "$tmp/bad.png"
check "no output after errors" test ! -e "$tmp/bad.png"
# Two surfaces, translucent, with every crossing in the EXR.
expect 0 "$tmp/two.exr" render "${f[@]}" --formula "x^2+y^2+z^2-0.25" --opacity 0.5 --layers 4 --aov roots,depth \
  --size 32x32 -o "$tmp/two.exr"
check "two-surface EXR written" test -s "$tmp/two.exr"
expect 2 "the export writes one opaque surface" export torus-villarceau-plane --format jsurf -o "$tmp/bad.jsurf"
check "no jsurf for a two-surface scene" test ! -e "$tmp/bad.jsurf"

# I/O: exit 3.
expect 3 "does not exist" render --size 16x16 -o "$tmp/missing/dir/x.png"
expect 3 "unknown image format" render --size 16x16 -o "$tmp/x.bmpx"
expect 3 "scene file $tmp/none.toml does not exist: check the path" render --scene "$tmp/none.toml" -o "$tmp/x.png"
mkdir "$tmp/ro" && chmod 555 "$tmp/ro"
if [ "$(id -u)" -ne 0 ]; then expect 3 "not writable" render --size 16x16 -o "$tmp/ro/x.png"; fi

# Reproducible images: --from re-renders from the metadata; AOVs as EXR channels.
expect 0 "$tmp/t.png" render torus --size 48x32 --param R=0.8 -o "$tmp/t.png"
expect 0 "$tmp/t2.png" render --from "$tmp/t.png" -o "$tmp/t2.png"
check "--from reproduces the image" cmp -s "$tmp/t.png" "$tmp/t2.png"
# --layers is recorded too: a translucent Kummer at one layer comes back at one layer, not 8.
expect 0 "$tmp/k1.png" render kummer-translucent --size 32x32 --layers 1 -o "$tmp/k1.png"
expect 0 "$tmp/k8.png" render kummer-translucent --size 32x32 -o "$tmp/k8.png"
check "one layer draws another image than eight" bash -c "! cmp -s '$tmp/k1.png' '$tmp/k8.png'"
expect 0 "$tmp/k1again.png" render --from "$tmp/k1.png" -o "$tmp/k1again.png"
check "--from keeps the recorded --layers" cmp -s "$tmp/k1.png" "$tmp/k1again.png"
expect 0 "$tmp/a.exr" render sphere --size 24x24 --aov depth,position,normal -o "$tmp/a.exr"
expect 2 "only EXR holds" render sphere --size 24x24 --aov depth -o "$tmp/a.png"
printf 'not an image' >"$tmp/junk.png"
expect 3 "cannot read image" render --from "$tmp/junk.png" -o "$tmp/j.png"
# A 1x1 PNG made elsewhere: no Surfcast metadata.
echo 'iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhfDwAChwGA60e6kgAAAABJRU5ErkJggg==' | base64 -d >"$tmp/plain.png"
expect 2 "no Surfcast metadata" render --from "$tmp/plain.png" -o "$tmp/j.png"
check "no output for a bad --from" test ! -e "$tmp/j.png"

# Export for the peers benchmark: a surf script and a POV-Ray poly with C(d+3,3) terms.
expect 0 "surface = ((((x^2)+(y^2))+(z^2))-(a^2));" export sphere --format surf
expect 0 "poly { 2, <1,0,0,0,1,0,0,1,0,-1> sturm" export sphere --format povray
expect 2 "stops at degree 35" export --formula "x^36+y" --format povray

# The GPU renderer through each headless backend, and the CPU renderer; a build without GL
# (SURFCAST_WITH_GL=OFF) renders on the CPU by default and refuses the GPU in one line.
if "$sc" --version -v | grep -q 'GL=ON'; then
  with_gl=1
  expect 0 "$tmp/egl.png" render sphere --gl egl --size 32x32 -v -o "$tmp/egl.png"
  check "EGL context used" grep -q "gpu: EGL" "$tmp/err"
  expect 0 "$tmp/osm.png" render sphere --gl osmesa --size 32x32 -v -o "$tmp/osm.png"
  check "OSMesa context used" grep -q "gpu: OSMesa" "$tmp/err"
  same_a="$tmp/egl.png" same_b="$tmp/osm.png"
  # --renderer auto (the default) on llvmpipe, a software rasterizer: a one-shot Barth at 64x48
  # goes to the CPU renderer, a degree-36 surface at 256x256 through GL (0.5 s there, 1.3-1.7 s
  # on the CPU); -v and the metadata say which and why. A GL option means the GPU.
  expect 0 "renderer cpu (auto: software GL only; estimated" render barth-sextic --size 64x48 -v -o "$tmp/auto.png"
  check "auto drew on the CPU" grep -q "(cpu)" "$tmp/err"
  check "auto's metadata: the renderer used" grep -aq "surfcast:renderer.cpu" "$tmp/auto.png"
  check "auto's metadata: why" grep -aq "surfcast:renderer-choice.cpu (auto: software GL only" "$tmp/auto.png"
  expect 0 "renderer gpu (auto: software GL only; estimated" render --formula "x^36+y^36+z^36+x*y*z-1" \
    --clip sphere:1.5 --size 256x256 -v -o "$tmp/auto-36.png"
  check "auto drew degree 36 through GL" grep -q "gpu: EGL" "$tmp/err"
  check "auto's degree-36 metadata" grep -aq "surfcast:renderer.gpu" "$tmp/auto-36.png"
  expect 0 "gpu: EGL" render barth-sextic --size 64x48 --precision auto -v -o "$tmp/auto-gl.png"
  # -v names the precision a certified frame ran in, translucent (the compositing pass) as opaque:
  # a one-shot of either is double where llvmpipe has fp64, float where it is hidden.
  for fp64 in "" -GL_ARB_gpu_shader_fp64; do
    MESA_EXTENSION_OVERRIDE=$fp64 expect 0 "certified in" render sphere --renderer gpu --size 24x24 -v -o "$tmp/p1.png"
    opaque=$(grep -o "certified in [a-z]*" "$tmp/err")
    MESA_EXTENSION_OVERRIDE=$fp64 expect 0 "certified in" render sphere --renderer gpu --opacity 0.5 --size 24x24 -v \
      -o "$tmp/p2.png"
    check "translucent, fp64 '$fp64': the precision -v names ($opaque)" grep -q "$opaque" "$tmp/err"
  done
  # An A/B in one run: each scene on each precision in turn, a row each, then min and median.
  expect 0 "# sphere, wall ms min / median of 2 rounds: float" bench --precision float,auto --rounds 2 --frames 1 \
    --surfaces sphere --gpu-sizes 32
  check "four rows: two rounds of two precisions" test "$(grep -c '^sphere@' "$tmp/out")" -eq 4
  check "the ratio to the first precision" grep -q "; auto .* (x" "$tmp/out"
  expect 2 "--precision: fast not in" bench --precision float,fast
  # --passes: "GPU" by pass. Plain float has a column pass and no certified start; certified float
  # (fp64 hidden: no first frame in double) the CPU's start and no column pass; both a root pass.
  pass_field() { sed -n "s/^#   passes of $1, ms per frame: .*$2 \([0-9.]*\)[,)]* .*/\1/p" "$tmp/out"; }
  MESA_EXTENSION_OVERRIDE=-GL_ARB_gpu_shader_fp64 \
    expect 0 "#   passes of barth-sextic@auto, ms per frame: column" bench --passes --precision float,auto \
    --frames 2 --surfaces barth-sextic --gpu-sizes 96
  check "float: no certified start" test "$(pass_field barth-sextic@float start)" = 0.00
  check "float: a column pass" awk "BEGIN { exit !($(pass_field barth-sextic@float column) > 0) }"
  check "auto: the CPU's start" awk "BEGIN { exit !($(pass_field barth-sextic@auto start) > 0) }"
  check "auto: no column pass" test "$(pass_field barth-sextic@auto column)" = 0.00
  check "auto: a root pass" awk "BEGIN { exit !($(pass_field barth-sextic@auto root) > 0) }"
  # The root pass split in two: up to its contraction, and the finder (the rest).
  check "auto: a contraction" awk "BEGIN { exit !($(pass_field barth-sextic@auto contraction) > 0) }"
  check "float: a contraction" awk "BEGIN { exit !($(pass_field barth-sextic@float contraction) > 0) }"
  check "a GL option: no estimate" bash -c "! grep -q 'auto: software' '$tmp/err'"
else
  with_gl=0
  expect 4 "built without GL (SURFCAST_WITH_GL=OFF): use --renderer cpu" render sphere --renderer gpu -o "$tmp/g.png"
  expect 4 "built without GL (SURFCAST_WITH_GL=OFF): use surfcast bench --stage cpu" bench
  expect 0 "(cpu)" render sphere --size 32x32 -v -o "$tmp/cpu-default.png"
  expect 0 "$tmp/cpu1.png" render sphere --size 32x32 --threads 1 -o "$tmp/cpu1.png"
  same_a="$tmp/cpu-default.png" same_b="$tmp/cpu1.png"
fi
expect 0 "(cpu)" render sphere --renderer cpu --size 32x32 -v -o "$tmp/cpu.png"

# Turntables and animations: numbered frames, sub-ranges, resuming, determinism.
mkdir "$tmp/tt"
expect 0 "torus_002.png .. $tmp/tt/torus_003.png (2 rendered" render torus --turntable 6 --frames 2-3 --size 24x24 -o "$tmp/tt/torus_###.png"
check "only the sub-range rendered" test "$(ls "$tmp/tt" | tr '\n' ' ')" = "torus_002.png torus_003.png "
expect 0 "(4 rendered, 2 existing kept)" render torus --turntable 6 --size 24x24 -o "$tmp/tt/torus_###.png"
expect 0 "(6 rendered, 0 existing kept)" render torus --turntable 6 --size 24x24 --overwrite -o "$tmp/tt/torus_###.png"
check "turntable frames differ" bash -c "! cmp -s '$tmp/tt/torus_000.png' '$tmp/tt/torus_001.png'"
check "a full turn returns" test -s "$tmp/tt/torus_005.png"
expect 0 "anim_0000.png .. $tmp/tt/anim_0002.png (3 rendered" render torus --animate r=0.1:0.5 --count 3 --size 24x24 -o "$tmp/tt/anim.png"
expect 2 "--animate 'r=0.1'" render torus --animate r=0.1 -o "$tmp/tt/bad.png"
expect 2 "--frames '5-9'" render torus --turntable 6 --frames 5-9 -o "$tmp/tt/bad.png"
expect 0 "$tmp/same1.png" render barth-sextic --size 64x64 -o "$tmp/same1.png"
expect 0 "$tmp/same2.png" render barth-sextic --size 64x64 -o "$tmp/same2.png"
check "the same scene twice gives the same bytes" cmp -s "$tmp/same1.png" "$tmp/same2.png"

# SURFER's .jsurf files, with the unsupported keys reported.
data=$(cd "$(dirname "$0")/data" && pwd)
expect 0 "jsurf keys not supported, ignored: antialiasing_level" \
  render "$data/barth.jsurf" --size 48x48 -o "$tmp/j1.png"
check "jsurf rendered" test -s "$tmp/j1.png"
expect 2 "malformed.jsurf:3: rotation_matrix needs 16 numbers" render --scene "$data/malformed.jsurf" -o "$tmp/j2.png"
# Back to SURFER: export --format jsurf, and the file renders as the scene it came from.
check "export --format jsurf" "$sc" export endrass-octic --format jsurf -o "$tmp/e.jsurf"
check "the export has jsurf's keys" grep -q '^camera_transform=' "$tmp/e.jsurf"
expect 0 "$tmp/e1.png" render endrass-octic --size 48x48 -o "$tmp/e1.png"
expect 0 "$tmp/e2.png" render "$tmp/e.jsurf" --size 48x48 -o "$tmp/e2.png"
expect 0 "PASS" diff "$tmp/e1.png" "$tmp/e2.png" --fail 0.02 --failpercent 0.5
expect 2 "export --format jsurf: a .jsurf holds a clip sphere only" export torus --clip box:1.4 --format jsurf

# surfcast diff: exit 0 same, 1 different (idiff's thresholds), 3 unreadable.
expect 0 "PASS" diff "$tmp/t.png" "$tmp/t2.png"
expect 1 "FAILURE: sizes differ" diff "$tmp/t.png" "$tmp/barth.png"
expect 0 "PASS" diff "$same_a" "$same_b" --fail 0.02 --failpercent 1 -o "$tmp/d.png"
check "diff image written" test -s "$tmp/d.png"
expect 0 "$tmp/tor32.png" render torus --size 32x32 -o "$tmp/tor32.png"
expect 1 "FAILURE: max difference" diff "$same_a" "$tmp/tor32.png"
expect 3 "cannot read image" diff "$tmp/none.png" "$tmp/t.png"

# The viewer without a display: one line, exit 4.
DISPLAY= WAYLAND_DISPLAY= expect 4 "no display (DISPLAY is not set)" view sphere

# No renderer: exit 4, naming what was tried (glvnd finds no EGL vendor here).
if [ "$with_gl" -eq 1 ]; then
  __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent expect 4 "no OpenGL 3.3 context could be created (EGL:" \
    render --gl egl --size 16x16 -o "$tmp/g.png"
fi
check "no output without a renderer" test ! -e "$tmp/g.png"

# The OpenImageIO plugin missing (the executable alone in a folder): PNG still works; EXR is
# refused in one line, exit 3, before anything is rendered or written.
mkdir -p "$tmp/alone" && cp "$sc" "$tmp/alone/surfcast"
sc_real=$sc sc="$tmp/alone/surfcast"
# Alone it has no gallery either (found from its own path, nothing compiled in): said in one line.
expect 3 "no gallery found in $tmp/share/surfcast/assets/surfaces: set SURFCAST_ASSETS" render sphere -o "$tmp/alone.png"
export SURFCAST_ASSETS="$(cd "$(dirname "$0")/../assets" && pwd)"
expect 0 "$tmp/alone.png" render sphere --size 16x16 -o "$tmp/alone.png"
expect 3 "need the OpenImageIO plugin libsurfcast_oiio.so" render sphere --size 16x16 -o "$tmp/alone.exr"
check "no EXR without the plugin" test ! -e "$tmp/alone.exr"
SURFCAST_PLUGIN_DIR=$(dirname "$sc_real") expect 0 "$tmp/alone.exr" render sphere --size 16x16 -o "$tmp/alone.exr"
sc=$sc_real
unset SURFCAST_ASSETS

# surfcast singular (core/singular_points.h): Cayley's cubic's four nodes, as text and as JSON.
expect 0 "4 singular points: 4 nodes, 0 isolated, 0 cusps, 0 degenerate; 4 proven, 0 undecided; 0 curves" singular cayley-cubic
check "--json: four nodes at (+-1, +-1, +-1)" bash -c "'$sc' singular cayley-cubic --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
assert len(d[\"points\"]) == 4 and d[\"curves\"] == [] and d[\"undecided\"] == 0 and d[\"complete\"]
for p in d[\"points\"]:
    assert p[\"kind\"] == \"node\" and all(abs(abs(p[c]) - 1) < 1e-12 for c in \"xyz\") and p[\"f_bound\"] < 1e-9
    assert p[\"proven\"]
'"
# Cusps and worse are classified by the Hessian's rank at the point, and not proven: the
# 15-cusp quintic's 15 cusps, the nonic's 27 D4 points (rank 1) beside its 3 nodes.
expect 0 "15 singular points: 0 nodes, 0 isolated, 15 cusps, 0 degenerate; 0 proven, 15 undecided" singular quintic-15-cusps
expect 0 "30 singular points: 3 nodes, 0 isolated, 0 cusps, 27 degenerate; 3 proven, 27 undecided" singular nonic-27d4-3a1
check "--json: zitrus's two cusps at y = +-1/2, not proven, |f| bounded on their boxes" bash -c "'$sc' singular zitrus --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
assert len(d[\"points\"]) == 2 and d[\"undecided\"] == 2, d
for p in d[\"points\"]:
    assert p[\"kind\"] == \"cusp\" and not p[\"proven\"] and abs(abs(p[\"y\"]) - 0.5) < 1e-6 and p[\"f_bound\"] < 1e-4
    lo, hi = p[\"box\"]
    assert all(lo[i] <= p[c] <= hi[i] for i, c in enumerate(\"xyz\"))
'"
expect 0 "no real singular point inside the clip volume" singular torus
expect 0 "min s  median s" bench --singular cayley-cubic,kummer-quartic --repeat 1
check "bench --singular: a row a surface, with its counts" grep -Eq "^kummer-quartic +4 +16 +0 +0 +0 +16 +0 +0 " "$tmp/out"
expect 2 "no gallery surface named 'nosuch'" bench --singular nosuch
expect 2 "formula is identically zero" singular --formula "x*y-y*x"
expect 2 "it is a non-zero constant" singular --formula "3"
# A search that runs too long is stopped cleanly: what it found, then exit 6 and why.
expect 6 "stopped by --timeout after 1." singular --formula "(x^2+y^2+z^2-1)^20-x*y*z" \
  --clip sphere:1.5 --timeout 1
check "--timeout: progress on stderr" grep -q "singular points: [0-9]* boxes, 0 points so far" "$tmp/err"
expect 2 "a surface of degree 1 has no singular points" singular --formula "x+y"
finish
