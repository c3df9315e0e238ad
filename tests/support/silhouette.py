#!/usr/bin/env python3
"""silhouette.py A B [THRESHOLD]: the intersection over union of two images' silhouettes, the
pixels more than THRESHOLD (0.1) from the background colour (the top-left pixel's) in some
channel. PNG (8-bit RGB or
RGBA, as Surfcast writes it) and binary PPM (P6, as surf writes it), read with the standard
library alone. Prints "IoU X (A: N pixels, B: M pixels)"; exits 1 where the sizes differ.

silhouette.py --colours A B: how far the colours are apart where both silhouettes are, in
8-bit steps over the channels: "rms X p99 Y (N pixels)".

silhouette.py --ink A A0 B B0: the IoU of the ink two pictures add, A over A0 and B over B0
(the same scene without the ink): the pixels where a channel moved by more than 40 steps."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pixels import pixels_of, read_png, read_ppm  # noqa: E402


if len(sys.argv) == 6 and sys.argv[1] == "--ink":
    images = [pixels_of(path) for path in sys.argv[2:]]
    if len({(w, h) for w, h, _ in images}) != 1:
        print("sizes differ")
        sys.exit(1)
    ink = [[any(abs(p[c] - q[c]) > 40 for c in range(3)) for p, q in zip(images[2 * k][2], images[2 * k + 1][2])]
           for k in (0, 1)]
    both = sum(1 for x, y in zip(*ink) if x and y)
    either = sum(1 for x, y in zip(*ink) if x or y)
    print(f"IoU {both / max(1, either):.4f} (A: {sum(ink[0])} pixels, B: {sum(ink[1])} pixels)")
    sys.exit(0)

COLOURS = len(sys.argv) > 1 and sys.argv[1] == "--colours"
ARGS = sys.argv[2:] if COLOURS else sys.argv[1:]
THRESHOLD = float(ARGS[2]) if len(ARGS) > 2 else 0.1


def silhouette(path):
    data = open(path, "rb").read()
    width, height, channels, pixels = read_ppm(data) if data[:2] == b"P6" else read_png(data)
    background = pixels[0:3]
    mask, rgb = [], []
    for i in range(width * height):
        p = pixels[i * channels:i * channels + 3]
        mask.append(any(abs(p[c] - background[c]) > 255 * THRESHOLD for c in range(3)))
        rgb.append(p)
    return width, height, mask, rgb


(wa, ha, a, ca), (wb, hb, b, cb) = silhouette(ARGS[0]), silhouette(ARGS[1])
if (wa, ha) != (wb, hb):
    print(f"sizes differ: {wa}x{ha} and {wb}x{hb}")
    sys.exit(1)
if COLOURS:
    steps = sorted(abs(p[c] - q[c]) for x, y, p, q in zip(a, b, ca, cb) if x and y for c in range(3))
    rms = (sum(d * d for d in steps) / max(1, len(steps))) ** 0.5
    p99 = steps[int(0.99 * (len(steps) - 1))] if steps else 0
    print(f"rms {rms:.2f} p99 {p99} ({len(steps) // 3} pixels)")
    sys.exit(0)
both = sum(1 for x, y in zip(a, b) if x and y)
either = sum(1 for x, y in zip(a, b) if x or y)
print(f"IoU {both / max(1, either):.4f} (A: {sum(a)} pixels, B: {sum(b)} pixels)")
