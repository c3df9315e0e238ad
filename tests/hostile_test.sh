#!/usr/bin/env bash
# Hostile input (issue 36): what a careless or hostile user gives surfcast must never destroy a
# file, write outside its place, or be taken silently. Each group below failed before its fix.
# A final sweep runs many bad command lines in a folder of canary files and checks, for each, a
# distinct exit code (2 or 3), a short message without raw control characters, no "internal
# error", and every canary untouched with nothing new beside it.
# Usage: hostile_test.sh PATH/TO/surfcast
set -u
sc=$1
support=$(cd "$(dirname "$0")/support" && pwd)
source "$support/check.sh"
source "$support/expect.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
s=(--size 16x16)
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }

# 1. Output paths. A FIFO is written through (a reader gets the PNG), a character device too
# (/dev/null stays a device), a symbolic link is followed (the link stays, its target is
# replaced, its permissions kept), "-" is standard output; a folder is refused by name.
mkfifo pipe
(timeout 20 cat pipe >from-pipe.png) &
reader=$!
expect 0 "pipe" render sphere "${s[@]}" -o pipe
wait "$reader"
check "the FIFO is still a FIFO" test -p pipe
check "the FIFO's reader got a PNG" is_png from-pipe.png
# A private null device where the test may make one (root), so that a regression replaces it
# and not the machine's /dev/null.
if mknod null-device c 1 3 2>/dev/null; then
  expect 0 "null-device" render sphere "${s[@]}" -o null-device
  check "the device is still a character device" test -c null-device
  check "export -o DEVICE" "$sc" export sphere --format jsurf -o null-device
  check "the device is still a character device" test -c null-device
fi
echo old >target.png && chmod 600 target.png && ln -s target.png link.png
expect 0 "link.png" render sphere "${s[@]}" -o link.png
check "the link is still a link" test -L link.png
check "its target was written" is_png target.png
check "its target kept its permissions (0600)" test "$(stat -c %a target.png)" = 600
ln -s missing-folder/x.png dangling.png
expect 3 "output folder missing-folder does not exist (dangling.png links there)" render sphere "${s[@]}" -o dangling.png
"$sc" render sphere "${s[@]}" -o - >stdout.png 2>err
check "-o - writes the PNG to standard output, and prints no path into it" is_png stdout.png
check "-o -: the PNG is all of standard output" cmp -s stdout.png from-pipe.png
expect 0 "surface_equation=" export sphere --format jsurf -o -
mkdir folder
expect 3 "output folder is a folder: name a file in it" render sphere "${s[@]}" -o folder
check "the folder is still a folder" test -d folder
expect 2 "a sequence of frames needs a file name pattern" render sphere --turntable 2 "${s[@]}" -o -

# 2. Writes to standard output are checked: a full disk is exit 3, not 0.
for args in "export sphere --format jsurf" "list" "--help" "render sphere --size 16x16 -o -" \
  "render sphere --size 16x16 -o out-full.png"; do
  # shellcheck disable=SC2086
  "$sc" $args >/dev/full 2>err
  rc=$?
  check "surfcast $args >/dev/full: exit 3 (got $rc)" test "$rc" -eq 3
  check "surfcast $args >/dev/full: says why" grep -qF "cannot write standard output: No space left on device" err
done
# -o naming a full device: a private one where the test may make one (a regression would
# replace the machine's /dev/full, as it once did).
if mknod full-device c 1 7 2>/dev/null; then
  expect 3 "cannot write full-device: No space left on device" export sphere --format jsurf -o full-device
  expect 3 "cannot write full-device: No space left on device" render sphere "${s[@]}" -o full-device
  check "the full device is still a character device" test -c full-device
fi

# 3. A scene's name picks no path: without -o the image is a plain file in the current folder.
mkdir inside && cd inside || exit 1
printf 'name = "../escaped"\nformula = "x^2+y^2+z^2-1"\n' >up.toml
printf 'name = "/tmp/absolute-%s"\nformula = "x^2+y^2+z^2-1"\n' "$$" >abs.toml
printf 'name = ".hidden"\nformula = "x^2+y^2+z^2-1"\n' >dot.toml
expect 0 "_._escaped.png" render --scene up.toml "${s[@]}"
expect 0 "_tmp_absolute-$$.png" render --scene abs.toml "${s[@]}"
expect 0 "_hidden.png" render --scene dot.toml "${s[@]}"
check "nothing written above the current folder" test ! -e ../escaped.png
check "nothing written at the absolute name" test ! -e "/tmp/absolute-$$.png"
cd .. || exit 1
expect 0 "as a plain file name" render --help

# 4. Unknown names and empty values are errors, naming the valid ones.
expect 2 "--param 'RR=5': 'torus' has no parameter RR; its parameters: R, r" render torus --param RR=5 "${s[@]}"
expect 2 "--animate 'zz=0:1': 'torus' has no parameter zz; its parameters: R, r" render torus --animate zz=0:1 \
  "${s[@]}" -o anim.png
expect 2 "'sphere' has no parameter b; its parameters: a" render sphere --param b=1 "${s[@]}"
expect 0 "free.png" render --formula "x^2+y^2+z^2-r" --param r=2 "${s[@]}" -o free.png
for option in --opacity --fov --ortho --eye --target --up --clip --scene --from --animate; do
  expect 2 "$option has an empty value: give one" render sphere "$option" '' "${s[@]}" -o empty.png
done
expect 2 "--eye has an empty value" render sphere --eye= "${s[@]}" -o empty.png
expect 2 "formula:1:1: empty formula" render --formula '' -o empty.png
for option in "--frames 0-1" "--count 3" "--overwrite"; do
  # shellcheck disable=SC2086
  expect 2 "applies to a sequence of frames: add --turntable N or --animate P=A:B" render sphere $option \
    "${s[@]}" -o seq.png
done
check "no image for any of them" test ! -e empty.png -a ! -e seq.png -a ! -e anim_0000.png
# A scene file declaring a parameter its formula does not use: refused where it is declared.
printf 'formula = "x^2+y^2+z^2-a"\n[parameters]\na = 1\nzz = 2\n' >unused.toml
expect 2 "unused.toml:4: parameter zz is not in the formula (its parameters: a): remove it" render --scene unused.toml \
  -o unused.png
check "no image from it" test ! -e unused.png
# A .jsurf may declare one (SURFER opens it; Singular's surfer() always writes surface_parameter_a):
# dropped, and named with the ignored keys.
printf 'surface_equation=x^2+y^2+z^2-a\nsurface_parameter_a=1\nsurface_parameter_b=2\n' >unused.jsurf
expect 0 "ignored: surface_parameter_b (not in the formula)" render --scene unused.jsurf -o unused.png --size 32x32
# --from: junk in the recorded settings is refused, not replaced by defaults.
"$sc" render sphere "${s[@]}" -o recorded.png >/dev/null 2>&1
retext() { # IN OUT KEY VALUE: the PNG with tEXt KEY's value replaced
  python3 - "$@" <<'EOF'
import struct, sys, zlib
src, dst, key, value = sys.argv[1], sys.argv[2], sys.argv[3].encode(), sys.argv[4].encode()
data, out, i = open(src, "rb").read(), bytearray(), 8
out += data[:8]
while i < len(data):
    n, kind = struct.unpack(">I", data[i:i + 4])[0], data[i + 4:i + 8]
    body = data[i + 8:i + 8 + n]
    if kind == b"tEXt" and body.split(b"\0")[0] == key:
        body = key + b"\0" + value
    out += struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    i += 12 + n
open(dst, "wb").write(out)
EOF
}
retext recorded.png junk-aa.png surfcast:aa aa
retext recorded.png junk-layers.png surfcast:layers 99
expect 2 "junk-aa.png: its surfcast:aa 'aa' is not a whole number in 1..8" render --from junk-aa.png -o j.png
expect 2 "junk-layers.png: its surfcast:layers '99' is not a whole number in 1..16" render --from junk-layers.png \
  -o j.png
expect 0 "j.png" render --from junk-aa.png --aa 1 -o j.png
# .jsurf values out of range, and a singular rotation_matrix, with FILE:LINE.
"$sc" export sphere --format jsurf -o good.jsurf
for edit in 's/^light_status_0=.*/light_status_0=MAYBE/|light_status_0 '"'"'MAYBE'"'"': expected ON or OFF' \
  's/^front_material_shininess=.*/front_material_shininess=-3/|front_material_shininess '"'"'-3'"'"' is out of range' \
  's/^background_color=.*/background_color=2 0 0/|background_color '"'"'2 0 0'"'"' is out of range: each value must be in 0..1' \
  's/^front_material_color=.*/front_material_color=-1 0.5 0.5/|front_material_color '"'"'-1 0.5 0.5'"'"' is out of range' \
  's/^rotation_matrix=.*/rotation_matrix=0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1/|rotation_matrix is singular'; do
  sed "${edit%%|*}" good.jsurf >bad.jsurf
  line=$(diff good.jsurf bad.jsurf | sed -n 's/^\([0-9]*\)c.*/\1/p')
  expect 2 "bad.jsurf:$line: ${edit#*|}" render --scene bad.jsurf "${s[@]}" -o j2.png
done
check "no image from a bad .jsurf" test ! -e j2.png

# Memory: a render over the limit is refused before it allocates, with its estimate; bad_alloc
# past the estimate (a tight ulimit -v) is a clear exit 2, not "internal error".
big=(kummer-translucent --size 8192x8192 --aov depth,position,normal,roots --layers 16 -o big.exr)
# (55.1 GiB where the GPU may draw it, 43.3 on the CPU alone: a build without GL.)
expect 2 "(8192x8192, --aa 1, --layers 16, 43 channels), over the limit of 16.0 GiB (--memory-limit)" \
  render "${big[@]}" --memory-limit 16
expect 2 "over the limit of 0.5 GiB (--memory-limit): choose a smaller --size" render sphere --size 4096x4096 \
  --memory-limit 0.5 -o big.png
(
  ulimit -v 1500000
  expect 2 "out of memory: the render needs more memory than there is" render "${big[@]}" --memory-limit 100 \
    --renderer cpu
  echo "$pass $fail" >counts
)
read -r pass fail <counts
check "nothing written by a refused render" test ! -e big.exr -a ! -e big.png

# 5. Messages: where, escaped, cut.
expect 2 "formula nested too deeply: parentheses and signs more than 256 levels deep (a parenthesis counts 2)" \
  render --formula "$(printf '(%.0s' {1..128})x$(printf ')%.0s' {1..128})" -o m.png
expect 2 "unexpected character '\\x01'" render --formula "$(printf 'x^2\001+y')" -o m.png
check "the control character is not printed raw" bash -c "! grep -q $'\\x01' '$tmp/err'"
printf 'formula = "%sy+)"\n' "$(printf 'x+%.0s' {1..20000})" >long.toml
expect 2 "long.toml:1: formula:1:40003: missing operand before ')'" render --scene long.toml -o m.png
check "a 40 kB formula is not echoed whole" test "$(wc -c <err)" -lt 600
printf 'surface_equation=x^2+y^2+z^2-1+)\n' >bad-eq.jsurf
expect 2 "bad-eq.jsurf:1: formula:1:15: missing operand before ')'" render --scene bad-eq.jsurf -o m.png
printf '[[surface]]\nformula = "x^2+y^2+z^2-1"\n[[surface]]\nformula = "x+y+"\n' >two.toml
expect 2 "two.toml:4: surface 1 (the second): formula:1:5:" render --scene two.toml -o m.png
check "no image from any of them" test ! -e m.png

# 6. The sweep: bad command lines among canary files. Each must exit 2 or 3 with a short,
# printable message, leave every canary as it was and add no file.
mkdir sweep && cd sweep || exit 1
for f in a.png b.exr c.toml d.jsurf; do echo "canary $f" >"$f"; done
ln -s a.png link-to-a.png
sums() { find . -type f -o -type l | sort | xargs -d '\n' sha256sum 2>/dev/null; ls -la --time-style=+ . | awk '{print $1, $NF}'; }
before=$(sums)
long=$(printf 'x%.0s' {1..5000})
cases=(
  "render --formula x^2+y^2+z^2-1+) -o a.png"
  "render --formula x^41+y -o a.png"
  "render sphere --size 0x0 -o a.png"
  "render sphere --size 99999999x2 -o a.png"
  "render sphere --param a=inf -o a.png"
  "render sphere --param =1 -o a.png"
  "render sphere --opacity 2 -o a.png"
  "render sphere --aa 9 -o a.png"
  "render sphere --fov 0 -o a.png"
  "render sphere --fov 180 -o a.png"
  "render sphere --ortho -1 -o a.png"
  "render sphere --eye 0,0,0 --target 0,0,0 -o a.png"
  "render sphere --eye 1,nan,0 -o a.png"
  "render sphere --clip sphere:-1 -o a.png"
  "render sphere --clip sphere:0 -o a.png"
  "render sphere --scene c.toml -o a.png"
  "render --scene c.toml -o a.png"
  "render --scene d.jsurf -o a.png"
  "render --from c.toml -o a.png"
  "render --from a.png -o b.exr"
  "render sphere --aov depth -o a.png"
  "render sphere --aov nonsense -o b.exr"
  "render sphere -o ."
  "render sphere -o link-to-a.png/x.png"
  "render sphere --turntable 0 -o a.png"
  "render sphere --animate a=0:nan -o a.png"
  "render sphere --frames 1-0 --turntable 3 -o a.png"
  "render $long -o a.png"
  "render --formula $long -o a.png"
  "export sphere --format nonsense -o c.toml"
  "export kummer-translucent --format jsurf -o d.jsurf"
  "diff a.png b.exr"
  "diff a.png a.png -o b.exr"
  "list --nonsense"
  "bench --stage cpu --surfaces nonsense"
)
for c in "${cases[@]}"; do
  # shellcheck disable=SC2086
  "$sc" $c >out.txt 2>err.txt
  rc=$?
  shown="surfcast ${c:0:80}"
  check "$shown: exit 2 or 3 (got $rc)" test "$rc" -eq 2 -o "$rc" -eq 3
  check "$shown: says what is wrong" grep -q '^surfcast: ' err.txt
  check "$shown: no internal error" bash -c "! grep -q 'internal error' err.txt"
  check "$shown: a short message ($(wc -c <err.txt) bytes)" test "$(wc -c <err.txt)" -lt 1200
  check "$shown: no raw control characters" bash -c "! LC_ALL=C grep -q '[[:cntrl:]]' <(tr -d '\n' <err.txt)"
  rm -f out.txt err.txt
  after=$(sums)
  if [ "$after" != "$before" ]; then
    check "$shown: the canaries are untouched and nothing new appeared" false
    diff <(echo "$before") <(echo "$after") >&2
    before=$after
  fi
done
cd .. || exit 1

finish
