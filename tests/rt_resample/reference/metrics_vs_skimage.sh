#!/usr/bin/env bash
# The bench's PSNR and SSIM against scikit-image's (Debian python3-skimage, an independent
# implementation) on a real experiment output: 30 compounded 12-degree rotations of skimage's camera
# and astronaut, PSNR over the central disc (radius 0.4 min(W,H)), SSIM map averaged over the disc.
# Usage: metrics_vs_skimage.sh RT_WARP RT_QUALITY
set -euo pipefail
warp=$1 quality=$2
data=/usr/lib/python3/dist-packages/skimage/data
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for img in camera astronaut; do
  "$warp" --quiet --reference --kernel omoms3 --rotate 12 --repeat 30 --border half-symmetric "$data/$img.png" "$tmp/$img.pfm"
  ours=$("$quality" --compare "$data/$img.png" "$tmp/$img.pfm")
  theirs=$(/usr/bin/python3 - "$data/$img.png" "$tmp/$img.pfm" <<'PY'
import sys
import numpy as np
from skimage import io
from skimage.metrics import structural_similarity
ref = io.imread(sys.argv[1]).astype(np.float64)
with open(sys.argv[2], 'rb') as f:
    kind = f.readline().strip(); w, h = map(int, f.readline().split()); scale = float(f.readline())
    a = np.frombuffer(f.read(), dtype='<f4' if scale < 0 else '>f4')
out = a.reshape((h, w, 3) if kind == b'PF' else (h, w))[::-1].astype(np.float64)
yy, xx = np.mgrid[0:h, 0:w]
disc = (xx - (w - 1) / 2) ** 2 + (yy - (h - 1) / 2) ** 2 <= (0.4 * min(h, w)) ** 2
print('psnr_db %.6f' % (10 * np.log10(255 ** 2 / np.mean((ref - out)[disc] ** 2))))
chans = [(ref, out)] if ref.ndim == 2 else [(ref[..., c], out[..., c]) for c in range(3)]
s = [structural_similarity(r, o, gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
                           data_range=255, full=True)[1][disc].mean() for r, o in chans]
print('ssim %.6f' % np.mean(s))
PY
)
  echo "$img: ours: $(echo $ours)   scikit-image: $(echo $theirs)"
  /usr/bin/python3 - "$ours" "$theirs" <<'PY'
import sys
a = dict(l.split() for l in sys.argv[1].splitlines()); b = dict(l.split() for l in sys.argv[2].splitlines())
dp, ds = abs(float(a['psnr_db']) - float(b['psnr_db'])), abs(float(a['ssim']) - float(b['ssim']))
ok = dp < 1e-3 and ds < 1e-4
print('psnr difference %.2e dB, ssim difference %.2e: %s' % (dp, ds, 'ok' if ok else 'MISMATCH'))
sys.exit(0 if ok else 1)
PY
done
