#!/usr/bin/python3
"""What ideal CMYK inks can score on issue 16's colour metric, with and without overlap.

For each colour photo, a fine random dither at 4x the photo's resolution with the ideal process
inks of the cmyk preset (cyan, magenta, yellow, black on white), in two ways:

  juxtapose  each sub-pixel is paper or exactly one ink: no ink ever lies on another. The
             coverages are the non-negative least-squares mixture (sum <= 1) in encoded sRGB,
             the space in which `stipple tone --color` averages a render down to the photo.
  overprint  each ink falls on its own (independent uniform numbers per ink and sub-pixel) and
             multiplies where inks meet, with black taking the grey component (gcr 1).

Each dither is scored by `stipple tone --color` (mean DE2000 after a sigma-2 blur), and the
share of inked sub-pixels that carry two inks or more is printed. The juxtaposed dither is the
best that any layout without overlap can do at this resolution; the issue's "1.5-2.3" for scale
is the overprinted one.

Usage: /usr/bin/python3 scripts/dither_bounds.py [path/to/stipple]   (Debian's numpy, scipy, cv2)
"""
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np
from scipy.optimize import nnls

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PHOTOS = ["astronaut.png", "chelsea.png", "coffee.png", "rocket.jpg"]
INKS = np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0], [0, 0, 0]], float)  # C, M, Y, K
SUB = 4  # sub-pixels per photo pixel side


def coverages(image, mode):
    """Per pixel, the four inks' coverages, solved once per colour of a 32^3 table."""
    q = np.round(image * 31).astype(np.int64)
    keys = (q[..., 0] * 32 + q[..., 1]) * 32 + q[..., 2]
    out = np.zeros(image.shape[:2] + (4,))
    # paper + sum_k c_k (ink_k - paper) = t, with a slack ink (paper) so that sum c <= 1; the
    # heavy last row holds the sum.
    system = np.zeros((4, 5))
    system[:3, :4] = (INKS - 1).T
    system[3, :] = 10
    for key in np.unique(keys):
        t = np.array([key // 1024, (key // 32) % 32, key % 32]) / 31.0
        if mode == "juxtapose":
            c = nnls(system, np.concatenate([t - 1, [10]]))[0][:4]
        else:
            k = 1 - t.max()
            cmy = 1 - t / (1 - k) if k < 1 - 1e-9 else np.zeros(3)
            c = np.concatenate([np.clip(cmy, 0, 1), [k]])
        out[keys == key] = c
    return out


def dither(image, mode, rng):
    c = np.repeat(np.repeat(coverages(image, mode), SUB, 0), SUB, 1)
    shape = c.shape[:2]
    rgb = np.ones(shape + (3,))
    inks_here = np.zeros(shape, np.int64)
    if mode == "juxtapose":
        u, below = rng.random(shape), np.zeros(shape)
        for k in range(4):
            on = (u >= below) & (u < below + c[..., k])
            rgb[on] = INKS[k]
            inks_here += on
            below += c[..., k]
    else:
        for k in range(4):
            on = rng.random(shape) < c[..., k]
            rgb[on] *= INKS[k]
            inks_here += on
    inked = np.count_nonzero(inks_here)
    return rgb, (np.count_nonzero(inks_here >= 2) / inked if inked else 0.0)


def main():
    stipple = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/release/app/stipple")
    rng = np.random.default_rng(1)
    print(f"{'photo':14} {'mode':10} {'dE2000':>7} {'p95':>7} {'ink on ink':>11}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in PHOTOS:
            photo = os.path.join(ROOT, "gallery", "photos", name)
            image = cv2.imread(photo, cv2.IMREAD_COLOR)[:, :, ::-1].astype(np.float64) / 255
            for mode in ("juxtapose", "overprint"):
                rgb, both = dither(image, mode, rng)
                render = os.path.join(tmp, f"{mode}.png")
                cv2.imwrite(render, np.round(rgb[:, :, ::-1] * 255).astype(np.uint8))
                words = subprocess.run([stipple, "tone", "--color", photo, render], check=True,
                                       capture_output=True, text=True).stdout.split()
                mean, p95 = float(words[2]), float(words[4])
                print(f"{name:14} {mode:10} {mean:7.2f} {p95:7.2f} {100 * both:10.1f}%")


if __name__ == "__main__":
    main()
