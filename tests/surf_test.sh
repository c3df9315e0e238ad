#!/usr/bin/env bash
# surfcast surf (core/surf_script.h) against surf itself, and Singular's plot() through the
# surf command Surfcast installs (src/compat/surf). Needs surf-alggeo-nox and singular, which
# scripts/test installs; without them the test fails, it does not skip.
# Usage: surf_test.sh PATH/TO/surfcast PATH/TO/src/compat
set -u
sc=$(realpath "$1")
compat=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
support=$(cd "$(dirname "$0")/support" && pwd)
source "$support/check.sh"
source "$support/expect.sh"
for tool in surf-alggeo-nox Singular python3; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is not installed (scripts/test installs it)" >&2; exit 1; }
done

# The same view in surf and in Surfcast: an ellipsoid off the origin in every axis (a sign or an
# order of the view's steps wrong moves it), white background, one view statement each.
# Silhouettes agree to IoU >= 0.98: measured 0.987-0.995 at 300x300; the rest is the edge, which
# surf samples at pixel corners without anti-aliasing. A wrong rotation order measured 0.68-0.93.
# against NAME LEAST MASK SCRIPT: SCRIPT, with its save lines, run by surf (a PPM) and by surfcast
# surf (a PNG); their silhouettes (silhouette.py, pixels MASK from the background) must overlap
# by an IoU of LEAST at least.
against() {
  local name=$1 least=$2 mask=$3 script=$4
  printf '%s\ncolor_file_format=ppm;\nfilename="%s";\nsave_color_image;\n' "$script" "$tmp/$name.ppm" >"$tmp/$name-surf.pic"
  printf '%s\ncolor_file_format=png;\nfilename="%s";\nsave_color_image;\n' "$script" "$tmp/$name.png" >"$tmp/$name-surfcast.pic"
  (cd "$tmp" && surf-alggeo-nox "$name-surf.pic" >/dev/null 2>&1)
  expect 0 "$tmp/$name.png" surf "$tmp/$name-surfcast.pic"
  local iou
  iou=$(python3 "$support/silhouette.py" "$tmp/$name.ppm" "$tmp/$name.png" "$mask")
  echo "$name: $iou"
  check "$name: surf's picture and Surfcast's: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= $least)"
}
view() { # NAME STATEMENTS
  against "$1" 0.98 0.1 "width=300; height=300; set_size;
do_background=yes; background_red=255; background_green=255; background_blue=255;
$2
surface=(x-3)^2/4+(y-1)^2+(z-2)^2/9-4;
draw_surface;"
}
view plain ""
view rot_x "rot_x=0.5;"
view rot_y "rot_y=0.5;"
view rot_z "rot_z=0.5;"
view rotations "rot_x=0.3; rot_y=0.7; rot_z=-0.4;"
view scale "scale_x=0.5; scale_y=1.5;"
view origin "origin_x=2; origin_y=-1; origin_z=1;"
view order "origin_x=2; rot_z=0.6; first=rotate; second=translate;"
view central "perspective=central; spec_z=30;"
view wide "width=400; height=250;"
view radius "radius=6;"
# rotate(p, angle, axis), about each axis (the ellipsoid is off the origin in z, so a turn the
# wrong way about x or y moves its silhouette: rotate about y the wrong way measured 0.22).
for axis in xAxis yAxis zAxis; do
  against "rotate_$axis" 0.98 0.1 "width=300; height=300;
surface=rotate((x-3)^2/4+(y-1)^2+(z-2)^2/9-4, 0.7, $axis);
draw_surface;"
done
# Both renderers where the build has GL (a GL-free build runs these with the CPU's alone).
renderers=cpu
if "$sc" --version -v | grep -q 'GL=ON'; then renderers="cpu gpu"; fi
# surf's look (core/surf_look.h): its materials, point lights, spectator and depth cueing.
# Colours where both silhouettes are, in 8-bit steps: rms <= 2 (measured 1.06 on the default
# sphere, 0.9-1.4 on the others, on both renderers; the rest is surf's truncation to 8 bits and
# the silhouette's edge). Mutations measured: Surfcast's own lights rms 22; highlights seen along
# the ray instead of from the spectator, rms 12-20.
look() { # NAME STATEMENTS
  local name=$1 script="width=200; height=200;
$2
surface=x^2+y^2+z^2-81;
draw_surface;"
  against "$name" 0.98 0.1 "$script"
  for renderer in $renderers; do
    expect 0 "$tmp/$name.png" surf --renderer "$renderer" "$tmp/$name-surfcast.pic"
    local rms
    rms=$(python3 "$support/silhouette.py" --colours "$tmp/$name.ppm" "$tmp/$name.png")
    echo "$name ($renderer) colours: $rms"
    check "$name: surf's colours and Surfcast's ($renderer): $rms" python3 -c "import sys; sys.exit(not float('${rms#rms }'.split()[0]) <= 2.0)"
  done
}
look look_default ""
look look_flat "depth_cueing=no; illumination=ambient_light+diffuse_light;"
look look_lights "light1_vol=0; light5_vol=100; light5_red=255; light5_green=60; light5_blue=0; light9_vol=80; smoothness=40;"
look look_material "ambient=50; diffuse=30; reflected=90; smoothness=8; surface_red=200; surface_green=40;"
look look_rotated "rot_x=0.9; rot_y=0.4; depth_cueing=yes;"

# Cuts (cut_with_plane, cut_with_surface: app/surf_cuts.h): the ink each adds to its picture
# (silhouette.py --ink, the picture against itself without the cut) overlaps surf's by an IoU
# of LEAST. Measured at 300x300: planes' bands 0.84 and 0.84, a surface's 0.73 (surf draws a
# surface's line about 0.8 of Surfcast's width; a plane's widths agree). The width doubled
# measured 0.54, 0.53 and 0.36.
cuts() { # NAME LEAST VIEW CUTS
  local name=$1 least=$2 view=$3 cut=$4
  against "$name" 0.98 0.1 "width=300; height=300; $view
surface=x^2+y^2+z^2-64;
draw_surface;
$cut"
  against "$name-0" 0.98 0.1 "width=300; height=300; $view
surface=x^2+y^2+z^2-64;
draw_surface;"
  local iou
  iou=$(python3 "$support/silhouette.py" --ink "$tmp/$name.ppm" "$tmp/$name-0.ppm" "$tmp/$name.png" "$tmp/$name-0.png")
  echo "$name ink: $iou"
  check "$name: surf's cut and Surfcast's: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= $least)"
}
cuts cut_planes 0.75 "rot_x=0.5;" "curve_blue=0; curve_width=1; plane=z-3; cut_with_plane; curve_width=8; plane=y-2; cut_with_plane;"
cuts cut_tilted 0.75 "rot_y=0.7; rot_x=0.3;" "curve_width=4; curve_blue=0; plane=x+y-1; cut_with_plane;"
cuts cut_surface 0.5 "" "curve_green=0; curve_width=4; cutsurface1=(x-6)^2+y^2+z^2-30; cut_with_surface;"
expect 0 "1 cut drawn" surf "$tmp/cut_tilted-surfcast.pic"

# surf's quirks (core/surf_script.cpp), which its scripts depend on: -x^2 is (-x)^2, ^ is
# left-associative, yes is 0 and no is 1. Each formula's silhouette against surf's, IoU >= 0.9
# (measured 0.95-0.98 at 100x100; without the quirks 0.55, 0, 0.49).
quirk() { # NAME FORMULA
  against "$1" 0.9 0.1 "width=100; height=100;
surface=$2;
draw_surface;"
}
quirk quirk_sign "-x^2-y^2-z^2+25"
quirk quirk_power "2^3^2-x^2-y^2-z^2-39"
quirk quirk_yes "x^2+y^2+z^2-yes*25-25"
quirk quirk_no "x^2+y^2+z^2-25-10*no"

# A surf script as a scene: surfcast render SCRIPT.pic draws its last surface in surf's view,
# also from a file without an extension (told by its content).
expect 0 "$tmp/as-scene.png" render "$tmp/plain-surfcast.pic" --size 300x300 -o "$tmp/as-scene.png"
iou=$(python3 "$support/silhouette.py" "$tmp/plain.ppm" "$tmp/as-scene.png")
check "render SCRIPT.pic in surf's view: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= 0.98)"
cp "$tmp/plain-surfcast.pic" "$tmp/noextension"
expect 0 "$tmp/noext.png" render "$tmp/noextension" --size 300x300 -o "$tmp/noext.png"
check "a script without an extension is the same scene" "$sc" diff "$tmp/as-scene.png" "$tmp/noext.png" --fail 0 --failpercent 0
# export --format surf round-trips: the scene's view, clip and colours as a surf script, which
# surf-alggeo draws as Surfcast draws the scene (silhouettes: IoU >= 0.95, measured 0.958 on
# Barth's thin cones, 0.982 and 0.985), and which Surfcast draws back (>= 0.98, measured
# 0.983-0.9995). Before the view was exported: 0.35.
for scene in barth-sextic cayley-cubic kummer-quartic; do
  check "export $scene --format surf" "$sc" export "$scene" --format surf --size 200x200 --image "$tmp/$scene-surf.ppm" -o "$tmp/$scene.pic"
  (cd "$tmp" && surf-alggeo-nox "$scene.pic" >/dev/null 2>&1)
  expect 0 "$tmp/$scene-scene.png" render "$scene" --size 200x200 -o "$tmp/$scene-scene.png"
  expect 0 "$tmp/$scene-back.png" render "$tmp/$scene.pic" --size 200x200 -o "$tmp/$scene-back.png"
  iou=$(python3 "$support/silhouette.py" "$tmp/$scene-surf.ppm" "$tmp/$scene-scene.png")
  echo "$scene exported, surf: $iou"
  check "$scene: surf draws the exported view: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= 0.95)"
  iou=$(python3 "$support/silhouette.py" "$tmp/$scene-back.png" "$tmp/$scene-scene.png")
  echo "$scene exported, back: $iou"
  check "$scene: the exported script renders back: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= 0.98)"
done

# surf's own format, PPM (most of surf's scripts save it), written as surf writes it.
sed 's|plain.png|plain-surfcast.ppm|; s|color_file_format=png|color_file_format=ppm|' "$tmp/plain-surfcast.pic" >"$tmp/ppm.pic"
expect 0 "plain-surfcast.ppm" surf "$tmp/ppm.pic"
check "a PPM like surf's" sh -c "head -c 2 '$tmp/plain-surfcast.ppm' | grep -q P6"
iou=$(python3 "$support/silhouette.py" "$tmp/plain.ppm" "$tmp/plain-surfcast.ppm")
check "the PPM's silhouette: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= 0.98)"

# A plane curve (draw_curve, Singular's plot() of a curve): the nodal cubic 1/2 x^3 + x^2 - y^2,
# red, curve_width 1.5. surf draws it on black whatever the background (the silhouette's
# background is the corner pixel's, so both compare), anti-aliased: its pixels at half the red
# and more against Surfcast's ink. Lines under two pixels thick move by half a pixel between
# the two: at 500x500 (a line 2.7 pixels thick) IoU >= 0.8, measured 0.895-0.955 (0.80-0.90 at
# 300x300); a view step the wrong way moves the curve off itself.
curve() { # NAME STATEMENTS
  against "$1" 0.8 0.5 "clip=none;
width=500; height=500; set_size;
curve_green=0; curve_blue=0; curve_width=1.5;
$2
curve=1/2*x^3+x^2-y^2;
draw_curve;"
}
curve curve ""
curve curve_rot_z "rot_z=0.5;"
curve curve_scale "scale_x=2;"
curve curve_origin "origin_x=3;"

# Singular's plot(): it writes a surf script to /tmp/surfPID and runs
# `surf /tmp/surfPID >/dev/null 2>&1 && DISPLAY_PROGRAM /tmp/surf.jpg`. With Surfcast's surf on
# PATH and a display program that keeps the picture, plot() returns without an error.
mkdir -p "$tmp/bin"
ln -s "$compat/surf" "$tmp/bin/surf"
for viewer in mimeopen xdg-open display; do
  printf '#!/bin/sh\ncp "$1" "%s/shown.jpg"\n' "$tmp" >"$tmp/bin/$viewer"
  chmod +x "$tmp/bin/$viewer"
done
cat >"$tmp/plot.sing" <<'SING'
LIB "surf.lib";
ring r = 0, (x,y,z), dp;
poly f = x^2*y^2+x^2*z^2+y^2*z^2-17*x*y*z;
plot(f);
quit;
SING
rm -f /tmp/surf.jpg
(cd "$tmp" && PATH="$tmp/bin:$PATH" SURFCAST="$sc" timeout 120 Singular -q plot.sing >"$tmp/singular.out" 2>&1)
check "Singular's plot() ran surf without an error: $(head -c 300 "$tmp/singular.out")" \
  sh -c "! grep -q 'failed\|error' '$tmp/singular.out'"
check "plot() showed a JPEG" sh -c "head -c 2 '$tmp/shown.jpg' | od -An -tx1 | grep -q 'ff d8'"
rm -f /tmp/surf.jpg "$tmp/shown.jpg"
cat >"$tmp/curve.sing" <<'SING'
LIB "surf.lib";
ring r = 0, (x,y), dp;
poly f = y^2-x^3-x^2+1/2*x^3;
plot(f);
quit;
SING
(cd "$tmp" && PATH="$tmp/bin:$PATH" SURFCAST="$sc" timeout 120 Singular -q curve.sing >"$tmp/singular.out" 2>&1)
check "Singular's plot() of a curve ran surf without an error: $(head -c 300 "$tmp/singular.out")" \
  sh -c "! grep -q 'failed\|error' '$tmp/singular.out'"
check "plot() of a curve showed a JPEG" sh -c "head -c 2 '$tmp/shown.jpg' | od -An -tx1 | grep -q 'ff d8'"
rm -f /tmp/surf.jpg

# Singular's own examples: `example plot;` (surf.lib) plots a plane curve and six surfaces,
# each through `surf FILE && DISPLAY /tmp/surf.jpg`. A surf on PATH keeps each script and runs
# compat/surf; the display program keeps each picture. Every picture appears, and each script
# drawn by surf-alggeo and by Surfcast agrees: silhouettes IoU >= 0.9 (measured 0.995-0.996 on
# the surfaces; the curve, surf's anti-aliased red on black against Surfcast's ink on white,
# 0.96 counting surf's pixels of half the red and more).
mkdir -p "$tmp/ex/bin"
printf '#!/bin/sh\nn=$(ls "%s"/ex/script-* 2>/dev/null | wc -l)\ncp "$1" "%s/ex/script-$n.pic"\nexec "%s/surf" "$@"\n' \
  "$tmp" "$tmp" "$compat" >"$tmp/ex/bin/surf"
for viewer in mimeopen xdg-open display; do
  printf '#!/bin/sh\nn=$(ls "%s"/ex/shown-* 2>/dev/null | wc -l)\ncp "$1" "%s/ex/shown-$n.jpg"\n' "$tmp" "$tmp" >"$tmp/ex/bin/$viewer"
done
chmod +x "$tmp"/ex/bin/*
printf 'LIB "surf.lib";\nexample plot;\nquit;\n' >"$tmp/ex/example.sing"
(cd "$tmp/ex" && PATH="$tmp/ex/bin:$PATH" SURFCAST="$sc" timeout 300 Singular -q example.sing >"$tmp/ex/singular.out" 2>&1)
check "example plot; ran without an error: $(grep -m1 -i 'error\|failed' "$tmp/ex/singular.out")" \
  sh -c "! grep -qi 'failed\|error' '$tmp/ex/singular.out'"
shown=$(ls "$tmp"/ex/shown-*.jpg 2>/dev/null | wc -l)
check "example plot; showed 7 pictures ($shown)" test "$shown" -eq 7
for script in "$tmp"/ex/script-*.pic; do
  n=$(basename "$script" .pic)
  check "$n: a JPEG shown" sh -c "head -c 2 '$tmp/ex/shown-${n#script-}.jpg' | od -An -tx1 | grep -q 'ff d8'"
  sed "s|^filename.*|filename = \"$tmp/ex/$n.ppm\";|; s|^color_file_format.*|color_file_format = ppm;|" "$script" >"$tmp/ex/$n-surf.pic"
  sed "s|^filename.*|filename = \"$tmp/ex/$n.png\";|; s|^color_file_format.*|color_file_format = png;|" "$script" >"$tmp/ex/$n-surfcast.pic"
  (cd "$tmp/ex" && timeout 120 surf-alggeo-nox "$n-surf.pic" >/dev/null 2>&1)
  expect 0 "$tmp/ex/$n.png" surf "$tmp/ex/$n-surfcast.pic"
  mask=0.1
  grep -q '^curve=' "$script" && mask=0.5
  iou=$(python3 "$support/silhouette.py" "$tmp/ex/$n.ppm" "$tmp/ex/$n.png" "$mask")
  echo "example plot, $n: $iou"
  check "example plot, $n: surf's picture and Surfcast's: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= 0.9)"
done

# Singular's Jupyter paths: plot() runs `surf-alggeo FILE` there, plot_jupyter() runs
# `singularsurf_jupyter FILE PID`; both are in compat beside surf.
mkdir -p "$tmp/jupyter"
for tool in surf surf-alggeo singularsurf_jupyter; do ln -s "$compat/$tool" "$tmp/jupyter/$tool"; done
printf 'width=64; height=64;\nsurface=x^2+y^2+z^2-25;\ndraw_surface;\nfilename="%s/alggeo.png";\nsave_color_image;\n' "$tmp" >"$tmp/alggeo.pic"
check "compat/surf-alggeo draws a script" env SURFCAST="$sc" "$tmp/jupyter/surf-alggeo" "$tmp/alggeo.pic"
check "its picture written" test -s "$tmp/alggeo.png"
cat >"$tmp/jupyter.sing" <<'SING'
LIB "surf_jupyter.lib";
ring r = 0, (x,y,z), dp;
poly f = x^2+y^2+z^2-1/2;
string s = plot_jupyter(f);
s;
quit;
SING
(cd "$tmp" && PATH="$tmp/jupyter:$PATH" SURFCAST="$sc" timeout 120 Singular -q jupyter.sing >"$tmp/jupyter.out" 2>&1)
jpg=$(grep -o '/tmp/surf[0-9]*\.jpg' "$tmp/jupyter.out" | tail -1)
check "plot_jupyter() returned its picture ($(head -c 200 "$tmp/jupyter.out"))" sh -c "test -n '$jpg' && head -c 2 '$jpg' | od -An -tx1 | grep -q 'ff d8'"
[ -n "$jpg" ] && rm -f "$jpg"

# surf's own example scripts (surf-alggeo-doc): every one runs (-n: parsed and run, the
# pictures it saves listed, none drawn), and the surface ones, each with a save of its last
# picture added, draw like surf-alggeo's: silhouettes IoU >= 0.95 (measured 0.964-0.997;
# kummer was 0.66 until rotate() turned about y the other way, as surf does). Not compared:
# chmutov_pn_16 (809x809 at degree 16, minutes on the CPU renderer), sextic3d (a stereo pair:
# Surfcast draws one eye and says so, 0.75), background (0.79) and cut_with_plane (0.87), whose
# differences are not understood yet; the curve ones are Singular's cases above.
examples=/usr/share/doc/surf-alggeo/examples
mkdir -p "$tmp/examples/bin"
for tool in rasttopnm ppmtoxpm convert; do printf '#!/bin/sh\ncat >/dev/null\n' >"$tmp/examples/bin/$tool"; done
chmod +x "$tmp"/examples/bin/*
ran=0
for f in $(find "$examples" -name '*.pic' -o -name '*.pic.gz' | sort); do
  name=$(basename "${f%.gz}" .pic)
  case $f in *.gz) zcat "$f" >"$tmp/examples/$name.pic" ;; *) cp "$f" "$tmp/examples/$name.pic" ;; esac
  expect 0 "" surf -n --allow-pipe "$tmp/examples/$name.pic"
  ran=$((ran + 1))
done
check "surf's examples found and run ($ran)" test "$ran" -ge 30
for name in 2surface2curves 9surfaces clebsch clebsch27lines colored_light cubic_co decic ellipsoidcut kummer quintic \
  sextic sextic_planes sextic_transparent steiner; do
  printf '\ncolor_file_format=ppm;\nfilename="%s/examples/%s-surf.ppm";\nsave_color_image;\n' "$tmp" "$name" |
    cat "$tmp/examples/$name.pic" - >"$tmp/examples/$name-surf.pic"
  printf '\ncolor_file_format=png;\nfilename="%s/examples/%s.png";\nsave_color_image;\n' "$tmp" "$name" |
    cat "$tmp/examples/$name.pic" - >"$tmp/examples/$name-surfcast.pic"
  (cd "$tmp/examples" && PATH="$tmp/examples/bin:$PATH" timeout 120 surf-alggeo-nox "$name-surf.pic" >/dev/null 2>&1)
  (cd "$tmp/examples" && PATH="$tmp/examples/bin:$PATH" "$sc" surf --allow-pipe "$name-surfcast.pic" >/dev/null 2>&1)
  iou=$(python3 "$support/silhouette.py" "$tmp/examples/$name-surf.ppm" "$tmp/examples/$name.png" 2>&1)
  echo "example $name: $iou"
  check "surf's example $name: $iou" python3 -c "import sys; sys.exit(not float('${iou#IoU }'.split()[0]) >= 0.95)"
done

# Errors name the script's line; a missing script is an I/O error.
printf 'surface = x^2+y^2-1;\ndraw_surface;\ncut_with_plane;\n' >"$tmp/cut.pic"
expect 2 "cut.pic:3:15: a cut needs plane = POLYNOMIAL;" surf "$tmp/cut.pic"
printf 'surface = x^2+y^2-1;\ndraw_surface;\nplane = x;\nsurf_nr = 2;\ncut_with_plane;\n' >"$tmp/cut.pic"
expect 2 "cut.pic:5:15: surf_nr is 2: the picture has surfaces 1 to 1" surf "$tmp/cut.pic"
printf 'width = 64;\nsurface = x^2 + ;\n' >"$tmp/typo.pic"
expect 2 "typo.pic:2:17: expected a value" surf "$tmp/typo.pic"
check "the error shows the line and a caret under column 17" python3 -c "
import sys; e = open('$tmp/err').read().splitlines()
assert e[1] == '  surface = x^2 + ;' and e[2] == '  ' + ' ' * 16 + '^', e"
expect 3 "cannot read the surf script" surf "$tmp/none.pic"
# A filename that pipes to a program ("| COMMAND", as surf's examples pipe to rasttopnm or
# convert): refused, unless --allow-pipe; then COMMAND gets the image in color_file_format.
printf 'width=40; height=30;\nsurface=x^2+y^2+z^2-25;\ndraw_surface;\ncolor_file_format=ppm;\nfilename="| cat >%s/piped.ppm";\nsave_color_image;\n' "$tmp" >"$tmp/pipe.pic"
expect 2 "pipe.pic:6:17: filename pipes to a program ('| cat >$tmp/piped.ppm'): give a file name" surf "$tmp/pipe.pic"
check "nothing ran without --allow-pipe" test ! -e "$tmp/piped.ppm"
expect 0 "| cat" surf --allow-pipe "$tmp/pipe.pic"
check "the command got a PPM of 40x30" sh -c "head -c 8 '$tmp/piped.ppm' | od -An -tx1 | tr -d ' \n' | grep -q '^50360a3430203330'"
sed 's|cat >.*piped.ppm|exit 3|' "$tmp/pipe.pic" >"$tmp/pipefail.pic"
expect 3 "pipefail.pic:6: ' exit 3' failed (exit 3) on the piped image" surf --allow-pipe "$tmp/pipefail.pic"
# Sun raster, surf's default format (steiner.pic saves one): the header surf writes.
printf 'width=40; height=30;\nsurface=x^2+y^2+z^2-25;\ndraw_surface;\ncolor_file_format=sun;\nfilename="%s/s.ras";\nsave_color_image;\n' "$tmp" >"$tmp/ras.pic"
expect 0 "$tmp/s.ras" surf "$tmp/ras.pic"
check "a Sun raster: magic, 40x30, 24 bits, 3600 bytes, standard" sh -c \
  "head -c 24 '$tmp/s.ras' | od -An -tx1 | tr -d ' \n' | grep -q '^59a66a95000000280000001e0000001800000e1000000001'"
# Dithering (dither_surface, save_dithered_image: core/dither.h), as surf's clebsch.pic and
# chmutov_pn_16.pic save it: PostScript, PBM, and PGM under a name without its extension
# (dithered_file_format says it); the background becomes white paper.
printf 'width=40; height=30;\nsurface=x^2+y^2+z^2-25;\ndraw_surface;\ndither_surface;\nfilename="%s/d.ps";\nsave_dithered_image;\nfilename="%s/d.pbm";\nsave_dithered_image;\ndither_file_format=pgm;\nfilename="%s/d.xxx";\nsave_dithered_image;\n' "$tmp" "$tmp" "$tmp" >"$tmp/dither.pic"
expect 0 "$tmp/d.xxx" surf "$tmp/dither.pic"
check "a PostScript image of 40x30" sh -c "head -1 '$tmp/d.ps' | grep -q '^%!PS' && grep -q '^40 30 1 \[40 0 0 -30 0 30\]' '$tmp/d.ps'"
check "a PBM of 40x30" sh -c "head -c 8 '$tmp/d.pbm' | od -An -tx1 | tr -d ' \n' | grep -q '^50340a3430203330'"
check "a PGM under .xxx, paper white at its corner" python3 -c "
d = open('$tmp/d.xxx', 'rb').read(); assert d.startswith(b'P5\n40 30\n255\n'); px = d[len(b'P5\n40 30\n255\n'):]
assert len(px) == 1200 and px[0] == 255 and 0 in px"
printf 'surface=x;\ndraw_surface;\ndithering_method=dot_diffusion;\ndither_surface;\n' >"$tmp/dot.pic"
expect 2 "dot.pic:4:15: dithering_method 5: surfcast dithers with" surf "$tmp/dot.pic"
# A script that draws and saves nothing (surf showed it in its window) saves SCRIPT.png here.
printf 'surface = x^2+y^2+z^2-25;\ndraw_surface;\n' >"$tmp/shown.pic"
(cd "$tmp" && "$sc" surf shown.pic >"$tmp/out" 2>&1)
check "an unsaved drawing is written as shown.png" test -s "$tmp/shown.png"
finish
