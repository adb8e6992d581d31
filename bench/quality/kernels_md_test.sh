#!/bin/sh
# CTest rt_quality_update_kernels_md: --update-kernels-md on a temporary file replaces what is
# between the markers, keeps every byte outside them, and refuses a file without markers (exit
# non-zero, the file and the output folder untouched). Usage: kernels_md_test.sh RT_QUALITY IMAGE WORKDIR
set -eu
q=$1 img=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir"
fail() { echo "FAIL: $*"; exit 1; }
md=$dir/kernels.md
printf '# Kernels\n\ntext before  \n<!-- rt-quality:begin -->\nOLD TABLE\n<!-- rt-quality:end -->\ntext after\nno newline at the end' >"$md"
"$q" --fast --images "$img" --crop 64x64 --kernels bspline1,sacht-published-linear --engine-frames 1 \
  --out "$dir/o" --update-kernels-md "$md"
head -n 4 "$md" >"$dir/before.got"
printf '# Kernels\n\ntext before  \n<!-- rt-quality:begin -->\n' >"$dir/before.want"
cmp "$dir/before.got" "$dir/before.want" || fail "text before the block changed"
sed -n '/^<!-- rt-quality:end -->$/,$p' "$md" >"$dir/after.got"
printf '<!-- rt-quality:end -->\ntext after\nno newline at the end' >"$dir/after.want"
cmp "$dir/after.got" "$dir/after.want" || fail "text after the block changed"
! grep -q "OLD TABLE" "$md" || fail "old block kept"
grep -q '^| bspline1 | 1 | 2 | 2 | - | - | 1.0000 | yes | ' "$md" || fail "no bspline1 row"
grep -q '^| sacht-published-linear | 1 | 2 | 1 | 0.5 | .* | 1.4716 | no | ' "$md" || fail "no sacht-published-linear row"
grep -q "Measured on .* on [0-9-]*: the times are for that machine" "$md" || fail "no CPU / date line"
test -f "$dir/o/quality.md" || fail "no quality.md"
# No markers: exit non-zero before any work, nothing written.
printf '# Kernels\n\nno markers here\n' >"$dir/plain.md"
cp "$dir/plain.md" "$dir/plain.orig"
if "$q" --fast --images "$img" --crop 64x64 --kernels bspline1 --engine-frames 0 --out "$dir/o2" \
  --update-kernels-md "$dir/plain.md" 2>"$dir/err"; then
  fail "accepted a file without markers"
fi
grep -q "rt-quality:begin" "$dir/err" || fail "message does not name the markers: $(cat "$dir/err")"
cmp "$dir/plain.md" "$dir/plain.orig" || fail "file without markers changed"
test ! -e "$dir/o2" || fail "output folder made for a refused run"
# An end marker before the begin marker is refused too.
printf '<!-- rt-quality:end -->\n<!-- rt-quality:begin -->\n' >"$dir/swapped.md"
cp "$dir/swapped.md" "$dir/swapped.orig"
if "$q" --fast --images "$img" --crop 64x64 --kernels bspline1 --engine-frames 0 --out "$dir/o3" \
  --update-kernels-md "$dir/swapped.md" 2>/dev/null; then
  fail "accepted swapped markers"
fi
cmp "$dir/swapped.md" "$dir/swapped.orig" || fail "swapped file changed"
echo kernels-md-ok
