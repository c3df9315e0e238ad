"""The AOVs of a render as images: depth, position and normal of Kummer's quartic.

    python examples/depth_and_normals.py [OUT_PREFIX]

With matplotlib: one figure with the three AOVs (OUT_PREFIX-aovs.png). Without it: the normal
map as a PNG from numpy alone (OUT_PREFIX-normals.png).
"""

import sys

import numpy as np

import surfcast


def main(prefix="kummer"):
    scene = surfcast.Scene.gallery("kummer-quartic")
    aov = surfcast.Renderer().render(scene, size=(384, 384), aov=("depth", "position", "normal"))
    hit = ~np.isnan(aov["depth"])
    print("hit %.1f%% of the pixels; depth %.3f .. %.3f" % (100 * hit.mean(), np.nanmin(aov["depth"]),
                                                          np.nanmax(aov["depth"])))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        normals = np.zeros(aov["normal"].shape[:2] + (4,), dtype=np.uint8)
        normals[..., :3] = np.nan_to_num((aov["normal"] * 0.5 + 0.5) * 255).astype(np.uint8)
        normals[..., 3] = 255
        surfcast.write_png(prefix + "-normals.png", normals)
        print(prefix + "-normals.png (matplotlib is not installed: the normal map only)")
        return
    fig, axes = plt.subplots(1, 3, figsize=(12, 4))
    axes[0].imshow(aov["depth"], cmap="viridis")
    axes[0].set_title("depth")
    axes[1].imshow(np.nan_to_num(np.linalg.norm(aov["position"], axis=2)), cmap="magma")
    axes[1].set_title("|position|")
    axes[2].imshow(np.nan_to_num(aov["normal"] * 0.5 + 0.5))
    axes[2].set_title("normal")
    for a in axes:
        a.axis("off")
    fig.savefig(prefix + "-aovs.png", dpi=100, bbox_inches="tight")
    print(prefix + "-aovs.png")


if __name__ == "__main__":
    main(*sys.argv[1:])
