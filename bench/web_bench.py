"""The web page's figures beside the native renderer's, in one run (scripts/bench-web):
load to first picture, and per surface the wall time of a 512x512 frame and the share of rays
repaired on the CPU, in headless Chromium on SwiftShader (WebGL2 on the CPU; the repair in
WebAssembly, one thread) and natively on llvmpipe through `surfcast bench`, once on OpenGL ES
3.0 (the page's programs) and once on desktop GL (fp64 where llvmpipe has it).

  web_bench.py BUILD_WEB SURFCAST [FRAMES]
"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "web"))
from browser import browser, open_page, serve  # noqa: E402

SURFACES = ["barth-sextic", "endrass-octic", "sarti-dodecic"]
SIZE = 512


def native(surfcast, name, frames, gl):
    """(best wall ms, repaired %) of `surfcast bench` on one surface."""
    out = subprocess.run([surfcast, "bench", "--surfaces", name, "--gpu-sizes", f"{SIZE}x{SIZE}", "--frames",
                          str(frames), "--gl", gl], check=True, capture_output=True, text=True).stdout
    header = next(line for line in out.splitlines() if line.startswith("surface "))
    row = next(line for line in out.splitlines() if line.startswith(name))
    columns = dict(zip(header.split(), row.split()))
    renderer = next(line for line in out.splitlines() if line.startswith("# surfcast bench"))
    return float(columns["wall"]), columns["repaired"], renderer.split(": ", 1)[1].split(";")[0]


def main():
    root, surfcast = sys.argv[1], os.path.abspath(sys.argv[2])
    frames = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    httpd = serve(root)
    driver = browser()
    try:
        first = open_page(driver, f"http://127.0.0.1:{httpd.server_address[1]}/index.html")
        print(f"page: {driver.execute_script('return window.surfcastPage.renderer()')}")
        print(f"load to first picture (Barth's sextic at 512x512, shaders built): {first:.0f} ms")
        rows = []
        for name in SURFACES:
            driver.execute_script(f"window.surfcastPage.openGallery('{name}', 64)")
            times = [driver.execute_script(f"return window.surfcastPage.render({SIZE})") for _ in range(frames)]
            best = min(t["ms"] for t in times)
            fast = min(times, key=lambda t: t["ms"])
            print(f"{name}: page frame {fast['ms']:.0f} ms = CPU stage {fast['stageMs']:.0f} + certified start "
                  f"{fast['startMs']:.0f} + GL passes {fast['gpuMs']:.0f} + repair {fast['repairMs']:.0f} + readback "
                  f"{fast['readbackMs']:.0f} (ms)")
            repaired = 100.0 * times[-1]["repaired"] / max(1, times[-1]["rays"])
            es = native(surfcast, name, frames, "egl-es")
            desktop = native(surfcast, name, frames, "egl")
            rows.append((name, best, repaired, es, desktop))
    finally:
        driver.quit()
        httpd.shutdown()
    print(f"native ES: {rows[0][3][2]}\nnative desktop: {rows[0][4][2]}")
    print(f"{'surface':16} {'page ms':>8} {'page repaired':>14} {'ES ms':>7} {'ES repaired':>12} {'GL ms':>7} "
          f"{'GL repaired':>12}")
    for name, best, repaired, es, desktop in rows:
        print(f"{name:16} {best:8.0f} {repaired:13.4f}% {es[0]:7.1f} {es[1]:>12} {desktop[0]:7.1f} {desktop[1]:>12}")
    print(f"(page: best of {frames} frames of a still view; native: best wall of {frames} frames of a turning "
          f"camera, surfcast bench)")


if __name__ == "__main__":
    main()
