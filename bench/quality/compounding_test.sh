#!/bin/sh
# CTest rt_quality_compounding: the compounding curves on a 96x96 crop of chelsea for bspline1 (shift
# gain 1) and sacht-published-linear (gain 1.47), against what the kernels must do; n = 30 equals
# the rot30x12 column of a plain run; the Fig. 3.12 plot of a plain run on a 48x48 crop. Usage: compounding_test.sh RT_QUALITY IMAGE WORKDIR
set -eu
q=$1 img=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir"
ks=bspline1,sacht-published-linear
"$q" --compounding="$img" --kernels $ks --crop 96x96 --steps 1,2,3,5,10,30,60 --threads 2 --out "$dir/c"
"$q" --fast --images "$img" --kernels $ks --crop 96x96 --threads 1 --out "$dir/q"
csv=$dir/c/compounding.csv
test -s "$dir/c/compounding_chelsea.svg"
# kernel,image,steps,degrees,psnr_db,ssim,shift_gain,stable
psnr() { awk -F, -v k="$1" -v n="$2" '$1 == k && $3 == n { print $5 }' "$csv"; }
fail() { echo "FAIL: $*"; exit 1; }
# bspline1 interpolates: n = 1, 2 (360 and 180 degrees) map pixels onto pixels and are exact.
awk -v a="$(psnr bspline1 1)" -v b="$(psnr bspline1 2)" 'BEGIN { exit !(a > 100 && b > 100) }' ||
  fail "bspline1 n=1,2 not exact"
# Gain 1: compounding blurs but does not blow up (from n = 3 to n = 60 it loses less than 10 dB).
awk -v a="$(psnr bspline1 3)" -v b="$(psnr bspline1 60)" 'BEGIN { exit !(b > 20 && b > a - 10) }' ||
  fail "bspline1 falls from $(psnr bspline1 3) to $(psnr bspline1 60) dB"
# Gain 1.47: after many steps far below its value at small n (the amplified frequencies win).
awk -v a="$(psnr sacht-published-linear 5)" -v b="$(psnr sacht-published-linear 60)" \
  'BEGIN { exit !(b == "nan" || b == "-nan" || b < a - 20) }' ||
  fail "sacht-published-linear n=60 $(psnr sacht-published-linear 60) dB not far below n=5 $(psnr sacht-published-linear 5)"
# n = 30 is rot30x12 (the same numbers, printed alike).
for k in bspline1 sacht-published-linear; do
  a=$(awk -F, -v k=$k '$1 == k && $3 == 30 { print $5 "," $6 }' "$csv")
  b=$(awk -F, -v k=$k '$1 == k && $3 == "rot30x12" { print $5 "," $6 }' "$dir/q/quality.csv")
  test -n "$a" && test "$a" = "$b" || fail "$k: compounding n=30 '$a' != rot30x12 '$b'"
done
# The unstable kernel is dashed, the stable one solid.
test "$(grep -c "<polyline.*stroke-dasharray" "$dir/c/compounding_chelsea.svg")" = 1 || fail "dash styles"
# The Fig. 3.12 plot through the same writer (nearest can return exactly: an infinite PSNR, skipped).
"$q" --images "$img" --kernels nearest,sacht-published-linear --crop 48x48 --out "$dir/f"
test "$(grep -c "<polyline" "$dir/f/fig3_12_chelsea.svg")" = 2 || fail "fig3_12 plot"
# Well-formed XML (the legend's "<=" escaped).
if command -v python3 >/dev/null; then
  for f in "$dir/c/compounding_chelsea.svg" "$dir/f/fig3_12_chelsea.svg"; do
    python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' "$f" || fail "$f is not well-formed XML"
  done
fi
echo compounding-ok
