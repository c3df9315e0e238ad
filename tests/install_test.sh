#!/usr/bin/env bash
# The installed tree: cmake --install into a prefix, the prefix moved elsewhere, then
# `surfcast list` and renders (PNG, and EXR through the plugin in lib/surfcast) from there, with
# no way back to the build or source tree; DESTDIR; and the Debian package (cpack).
# Usage: install_test.sh BUILD_DIR
set -u
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/support/check.sh"
# logged COMMAND...: runs it quietly; on failure its output goes to stderr under the FAIL line.
logged() { "$@" >"$tmp/out" 2>&1 || { head -c 600 "$tmp/out" >&2; return 1; }; }

check "cmake --install" logged cmake --install "$build" --prefix "$tmp/prefix"
mv "$tmp/prefix" "$tmp/moved"
sc="$tmp/moved/bin/surfcast"
check "bin/surfcast installed" logged test -x "$sc"
check "the plugin in lib/surfcast" logged test -f "$tmp/moved/lib/surfcast/libsurfcast_oiio.so"
check "the gallery in share/surfcast" logged test -f "$tmp/moved/share/surfcast/assets/surfaces/01-sphere.toml"
check "the README and the help text" logged test -s "$tmp/moved/share/doc/surfcast/README.md" -a -s "$tmp/moved/share/doc/surfcast/surfcast-help.txt"
check "the usage and errors documents beside it" logged test -s "$tmp/moved/share/doc/surfcast/docs/usage.md" -a -s "$tmp/moved/share/doc/surfcast/docs/errors.md"
check "nothing in the binary names the source tree" logged bash -c "! grep -qF '$(cd "$(dirname "$0")/.." && pwd)' '$sc'"
check "nothing in the binary names the build tree" logged bash -c "! grep -qF '$build' '$sc'"
# Run from elsewhere, with the build and source trees out of reach of the environment.
cd "$tmp"
unset SURFCAST_ASSETS SURFCAST_PLUGIN_DIR
check "surfcast list from the moved prefix" logged bash -c "'$sc' list | grep -q barth-sextic"
check "a PNG render from the moved prefix" logged "$sc" render barth-sextic --size 48x48 -o "$tmp/b.png"
check "the PNG written" logged test -s "$tmp/b.png"
check "an EXR render (plugin) from the moved prefix" logged "$sc" render sphere --size 16x16 -o "$tmp/s.exr"
# surf's command for Singular's plot(), in lib/surfcast/compat, runs the surfcast beside it.
printf 'width=24; height=24;\nsurface=x^2+y^2+z^2-25;\ndraw_surface;\nfilename="%s/surf.png";\nsave_color_image;\n' "$tmp" >"$tmp/s.pic"
check "lib/surfcast/compat/surf draws a surf script" logged env PATH=/usr/bin:/bin "$tmp/moved/lib/surfcast/compat/surf" "$tmp/s.pic"
check "its image written" logged test -s "$tmp/surf.png"
check "compat holds surf-alggeo and singularsurf_jupyter for Singular's Jupyter kernel" \
  test -x "$tmp/moved/lib/surfcast/compat/surf-alggeo" -a -x "$tmp/moved/lib/surfcast/compat/singularsurf_jupyter"
# surfer for Singular's surfer(): the viewer on a .jsurf without an extension; here, with no
# display, it says so and exits non-zero (4).
printf 'surface_equation=x^2+y^2+z^2-1\n' >"$tmp/surfer123"
check "lib/surfcast/compat/surfer says there is no display" logged bash -c \
  "env -u DISPLAY -u WAYLAND_DISPLAY PATH=/usr/bin:/bin '$tmp/moved/lib/surfcast/compat/surfer' '$tmp/surfer123' 2>&1 | grep -q 'no display'; test \${PIPESTATUS[0]} -eq 4"
check "the EXR written" logged test -s "$tmp/s.exr"
cd - >/dev/null

# DESTDIR: the files land under DESTDIR/prefix.
check "DESTDIR install" logged env DESTDIR="$tmp/dest" cmake --install "$build" --prefix /opt/surfcast
check "DESTDIR honoured" logged test -x "$tmp/dest/opt/surfcast/bin/surfcast" -a -f "$tmp/dest/opt/surfcast/lib/surfcast/libsurfcast_oiio.so"

# The Debian package, with the dependencies dpkg-shlibdeps finds and the layout under /usr.
check "cpack -G DEB" logged cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/deb"
deb=$(ls "$tmp"/deb/surfcast_*.deb 2>/dev/null | head -1)
check "a .deb written" logged test -n "$deb"
if [ -n "$deb" ]; then
  dpkg-deb -I "$deb" >"$tmp/info"
  dpkg-deb -c "$deb" >"$tmp/contents"
  check "Depends names libpng" logged grep -q '^ Depends:.*libpng16' "$tmp/info"
  check "Depends names libc" logged grep -q '^ Depends:.*libc6' "$tmp/info"
  if grep -q 'GL=ON' <("$build/surfcast" --version -v); then
    check "Depends names Mesa's EGL and drivers" logged grep -q '^ Depends:.*libegl-mesa0.*libgl1-mesa-dri' "$tmp/info"
  fi
  check "the package holds usr/bin/surfcast" logged grep -q ' ./usr/bin/surfcast$' "$tmp/contents"
  check "the package holds the plugin" logged grep -q ' ./usr/lib/surfcast/libsurfcast_oiio.so$' "$tmp/contents"
  check "the package holds the gallery" logged grep -q ' ./usr/share/surfcast/assets/surfaces/' "$tmp/contents"
fi

finish
