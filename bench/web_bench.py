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


def page_frames(driver, url, frames):
    """{name: (best ms, repaired %, the best frame)} and the load figure, for one page URL."""
    first = open_page(driver, url)
    out = {}
    for name in SURFACES:
        driver.execute_script(f"window.surfcastPage.openGallery('{name}', 64)")
        times = [driver.execute_script(f"return window.surfcastPage.render({SIZE})") for _ in range(frames)]
        fast = min(times, key=lambda t: t["ms"])
        out[name] = (fast["ms"], 100.0 * times[-1]["repaired"] / max(1, times[-1]["rays"]), fast)
    return first, driver.execute_script("return window.surfcastPage.threads()"), out


def main():
    root, surfcast = sys.argv[1], os.path.abspath(sys.argv[2])
    frames = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    plain, isolated = serve(root), serve(root, isolate=True)
    driver = browser()
    try:
        runs = [page_frames(driver, f"http://127.0.0.1:{h.server_address[1]}/index.html", frames)
                for h in (plain, isolated)]
        print(f"page: {driver.execute_script('return window.surfcastPage.renderer()')}")
    finally:
        driver.quit()
        plain.shutdown()
        isolated.shutdown()
    for first, threads, _ in runs:
        print(f"load to first picture on {threads} thread(s) (Barth's sextic at 512x512, shaders built): {first:.0f} ms")
    for name in SURFACES:
        ms, _, fast = runs[0][2][name]
        print(f"{name}: page frame {ms:.0f} ms = CPU stage {fast['stageMs']:.0f} + certified start "
              f"{fast['startMs']:.0f} + GL passes and repair {fast['gpuMs']:.0f} (of which the repair, its marks' "
              f"readback waiting for the passes, {fast['repairMs']:.0f}) + readback {fast['readbackMs']:.0f} (ms)")
    rows = [(name, native(surfcast, name, frames, "egl-es"), native(surfcast, name, frames, "egl")) for name in SURFACES]
    print(f"native ES: {rows[0][1][2]}\nnative desktop: {rows[0][2][2]}")
    t1, tn = runs[0][1], runs[1][1]
    print(f"{'surface':16} {'page ' + str(t1) + ' thr ms':>14} {'page ' + str(tn) + ' thr ms':>14} {'repaired':>10} "
          f"{'ES ms':>7} {'ES repaired':>12} {'GL ms':>7} {'GL repaired':>12}")
    for name, es, desktop in rows:
        one, many = runs[0][2][name], runs[1][2][name]
        print(f"{name:16} {one[0]:14.0f} {many[0]:14.0f} {one[1]:9.4f}% {es[0]:7.1f} {es[1]:>12} {desktop[0]:7.1f} "
              f"{desktop[1]:>12}")
    print(f"(page: best of {frames} frames of a still view; native: best wall of {frames} frames of a turning "
          f"camera, surfcast bench)")


if __name__ == "__main__":
    main()
