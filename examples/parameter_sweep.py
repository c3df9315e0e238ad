"""A contact sheet of a parameter family, from numpy arrays alone: Barth's sextic for a = 0.5 .. 1.5.

    python examples/parameter_sweep.py [OUT.png]

One Renderer for all frames (its GL context and programs stay warm); the sheet is assembled
with numpy and written with surfcast.write_png.
"""

import sys

import numpy as np

import surfcast

COLUMNS, ROWS, TILE = 4, 3, 192


def main(out="barth-family.png"):
    scene = surfcast.Scene.gallery("barth-sextic")
    renderer = surfcast.Renderer()
    values = np.linspace(0.5, 1.5, COLUMNS * ROWS)
    frames = list(renderer.animate(scene, "a", values[0], values[-1], len(values), size=(TILE, TILE)))
    sheet = np.zeros((ROWS * TILE, COLUMNS * TILE, 4), dtype=np.uint8)
    for i, frame in enumerate(frames):
        r, c = divmod(i, COLUMNS)
        sheet[r * TILE:(r + 1) * TILE, c * TILE:(c + 1) * TILE] = frame
    surfcast.write_png(out, sheet)
    print("%s: %d frames, a = %.2f .. %.2f (%s)" % (out, len(frames), values[0], values[-1], renderer.description))


if __name__ == "__main__":
    main(*sys.argv[1:])
