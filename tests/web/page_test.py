"""The web page in a real browser: headless Chromium on SwiftShader (WebGL2 on the CPU) loads
build-web/ from a local server and is driven as a user would (docs/web.md).

  page_test.py BUILD_WEB SURFCAST OUT_DIR

Checks, each against something the page did not compute itself:
- every gallery scene at 96x96 (one surface, several, translucent): the canvas against the native
  CPU renderer's image of the same scene (`surfcast render NAME --renderer cpu`): at least
  99.5% of the pixels within 2/255 a channel, the GPU agreement test's float tolerance
  (tests/gpu_agreement_test.cpp: float shading against double), and the page says the picture
  is exact; the rays the page repaired in WebAssembly against those the same programs repair
  natively on OpenGL ES (`--gl egl-es`);
- deep zoom onto nodes (10^6, 10^5 off the centre), decided in float, against the CPU
  renderer's PNG of the same scene;
- a picture that is not exact says so (the squared sphere: the undecided count native ES gives);
- a typed formula's identifiers become its sliders, and its scene file loads natively;
- a bad formula: the error names its column under the field, and the picture stays the last
  good surface's, pixel for pixel; a malformed .jsurf is refused, the scene kept;
- a share link, after a turn of the view: a fresh page opened on it shows the same scene and
  the same pixels;
- the saved PNG: `surfcast render --from` it reproduces the turned view (the same tolerance);
- a dropped .jsurf and two surfaces with colours and opacity set on the page, against the CPU
  renderer's images of the same files.
- a drag turns the view, two wheel steps and a two-finger pinch zoom it;
- the one-thread module on a plain server, the threads module (the same pixels) on one that
  sends the cross-origin isolation headers.
Prints the figures: load to first picture, a 512x512 frame, the share of rays repaired.
"""
import base64
import os
import re
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "support"))
sys.path.insert(0, os.path.dirname(__file__))
from browser import browser, open_page, serve  # noqa: E402
from pixels import pixels_of  # noqa: E402

SIZE = 96
# tests/gpu_agreement_test.cpp's kColorTolerance and kMinColorAgreementFloat: the page shades in
# float (WebGL2 has no doubles), the CPU renderer in double.
CHANNEL_TOLERANCE = 2
MIN_AGREEMENT = 0.995

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def settle(driver, timeout=60):
    """Waits until the page has drawn the full frame after its last move (its own frames would
    otherwise land between a test's frame and its reading)."""
    start = time.time()
    while not driver.execute_script("return window.surfcastPage.resting()"):
        if time.time() - start > timeout:
            raise SystemExit("page_test: the page did not come to rest")
        time.sleep(0.05)


def rendered(driver, size=SIZE):
    """A frame at size x size and the canvas's pixels after it, in one script: the page's own
    frames (a scheduled low-resolution one after a change, the full one when the view rests)
    cannot come between. Returns (the frame's answer, [RGB bytes a pixel], [alpha a pixel])."""
    frame, rgba = driver.execute_script(
        f"const f = window.surfcastPage.render({size}); return [f, window.surfcastPage.pixels()]")
    return frame, [bytes(rgba[i:i + 3]) for i in range(0, len(rgba), 4)], rgba[3::4]


def agreement(a, b):
    close = sum(1 for p, q in zip(a, b) if max(abs(x - y) for x, y in zip(p, q)) <= CHANNEL_TOLERANCE)
    return close / len(a)


def native(surfcast, out, *args):
    subprocess.run([surfcast, "render", *args, "--renderer", "cpu", "-o", out], check=True,
                   stdout=subprocess.DEVNULL)
    return pixels_of(out)


def native_es(surfcast, out, *args):
    """The same programs natively on OpenGL ES 3.0 (--gl egl-es, -v): (its pixels, the rays it
    repaired, the rays it left undecided), the counts from -v's shares of SIZE x SIZE rays."""
    log = subprocess.run([surfcast, "render", *args, "--size", f"{SIZE}x{SIZE}", "--renderer", "gpu", "--gl", "egl-es",
                          "-v", "-o", out], check=True, capture_output=True, text=True).stderr
    rays = [round(float(re.search(rf"([0-9.]+)% {what}", log).group(1)) / 100 * SIZE * SIZE)
            for what in ("repaired", "undecided")]
    return pixels_of(out)[2], rays[0], rays[1]


def png_text(path, key):
    """The text chunk `key` of a PNG (tEXt, or iTXt uncompressed, as Surfcast writes them)."""
    data, pos = open(path, "rb").read(), 8
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind in (b"tEXt", b"iTXt") and body.split(b"\0", 1)[0] == key.encode():
            rest = body.split(b"\0", 1)[1]
            return rest.decode("latin-1") if kind == b"tEXt" else rest[2:].split(b"\0", 2)[2].decode("utf-8")
        pos += 12 + length
    raise SystemExit(f"page_test: {path} has no {key}")


def save_scene(driver, path):
    """The page's scene as a scene file (what its share link and saved PNG carry)."""
    with open(path, "w", encoding="utf-8") as f:
        f.write(driver.execute_script("return window.surfcastPage.sceneToml()"))


def page_calls(driver, script):
    return driver.execute_script("return " + script)


def main():
    root, surfcast, out = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
    os.makedirs(out, exist_ok=True)
    httpd = serve(root)
    url = f"http://127.0.0.1:{httpd.server_address[1]}/index.html"
    driver = browser()
    try:
        first_ms = open_page(driver, url)
        renderer = page_calls(driver, "window.surfcastPage.renderer()")
        check(page_calls(driver, "window.surfcastPage.threads()") == 1, "a plain static server gets the one-thread module")
        print(f"renderer: {renderer}; load to first picture (512x512, shaders built): {first_ms:.0f} ms")
        check("barth-sextic" in page_calls(driver, "window.surfcastPage.sceneToml()"), "the page opens on Barth's sextic")
        check(page_calls(driver, "document.getElementById('status').textContent").startswith("exact:"),
              "the first picture says it is exact")
        driver.save_screenshot(os.path.join(out, "page.png"))

        # The gallery against the native CPU renderer.
        single_thread = {}
        # Every scene of the page's gallery (its buttons), as the user picks them.
        gallery = driver.execute_script(
            "return Array.from(document.querySelectorAll('#gallery button')).map(b => b.dataset.name)")
        files = [f for f in os.listdir(os.path.join(os.path.dirname(__file__), "..", "..", "assets", "surfaces"))
                 if f.endswith(".toml")]
        check(len(gallery) == len(files), f"the page's gallery holds the {len(gallery)} scenes of assets/surfaces")
        for name in gallery:
            scene = page_calls(driver, f"window.surfcastPage.openGallery('{name}', {SIZE})")
            frame, rgb, alpha = rendered(driver)
            single_thread[name] = rgb
            w, h, ref = native(surfcast, os.path.join(out, f"{name}-cpu.png"), name, "--size", f"{SIZE}x{SIZE}")
            share = agreement(rgb, ref)
            es, es_repaired, _ = native_es(surfcast, os.path.join(out, f"{name}-gles.png"), name)
            same = sum(1 for p, q in zip(rgb, es) if p == q) / len(rgb)
            # The same programs on SwiftShader and on llvmpipe: float rounding may differ in a
            # few rays, not the repair (a WebGL query read before its result: none repaired).
            check(abs(frame["repaired"] - es_repaired) <= 0.2 * es_repaired + 2,
                  f"{name}: {frame['repaired']} rays repaired in the page, {es_repaired} natively on OpenGL ES "
                  f"(--gl egl-es); {100 * same:.2f}% of the pixels identical to it")
            repaired = 100.0 * frame["repaired"] / max(1, frame["rays"])
            check(scene["ok"] and frame["ok"] and frame["exact"] and (w, h) == (SIZE, SIZE) and share >= MIN_AGREEMENT
                  and min(alpha) == 255,
                  f"{name}: {100 * share:.2f}% of the pixels within {CHANNEL_TOLERANCE}/255 of the CPU renderer's, "
                  f"{repaired:.3f}% of the rays repaired, exact: {frame['exact']}, {frame['ms']:.0f} ms")

        # Deep zoom, decided in float on WebGL2 (no doubles there): Cayley's node at a zoom of
        # about 10^6 (the view issue 35 found drawn wrong on every GPU path), and a quartic's
        # node at 10^5 seen off the centre of the picture (tests/deep_zoom_test.cpp's), each
        # scene read from the CPU renderer's PNG, against its pixels.
        for what, args in (("Cayley's node at 10^6", ["cayley-cubic", "--clip", "sphere:3.479", "--target", "1,1,-1",
                                                       "--eye", "3.4,3.8,0.6", "--fov", "0.000005"]),
                           ("a quartic's node at 10^5, off the centre", [
                               "--formula", "(x^2+y^2+z^2)^2-(x^2+0.5*y^2-z^2)", "--clip", "sphere:1.4", "--target",
                               "0.000001,0.0000015,0", "--eye", "1.9,1.3,2.6", "--fov", "0.0003"])):
            png = os.path.join(out, f"deep-{len(what)}-cpu.png")
            w, h, ref = native(surfcast, png, *args, "--size", f"{SIZE}x{SIZE}")
            opened = driver.execute_script(
                f"return window.surfcastPage.openSceneText(arguments[0], 'deep.toml', {SIZE})", png_text(png, "surfcast:scene"))
            frame, deep, _ = rendered(driver)
            share = agreement(deep, ref)
            check(opened["ok"] and frame["exact"] and share >= MIN_AGREEMENT,
                  f"{what}: {100 * share:.2f}% of the pixels within {CHANNEL_TOLERANCE}/255 of the CPU renderer's, "
                  f"{100 * frame['repaired'] / frame['rays']:.2f}% of the rays repaired in WebAssembly")

        # A picture that is not exact says so: the squared sphere has a double root on every ray
        # that meets it (no sign change to certify), and the CPU's paths leave those rays
        # undecided natively as in the page.
        squared = "(x^2+y^2+z^2-1)^2"
        page_calls(driver, f"window.surfcastPage.openGallery('sphere', {SIZE})")
        page_calls(driver, f"window.surfcastPage.setFormula('{squared}')")
        settle(driver)
        frame, _, _ = rendered(driver)
        shown = page_calls(driver, "document.getElementById('status').textContent")
        flagged = page_calls(driver, "document.getElementById('status').classList.contains('inexact')")
        squared_file = os.path.join(out, "squared.toml")
        save_scene(driver, squared_file)
        _, _, es_undecided = native_es(surfcast, os.path.join(out, "squared-gles.png"), squared_file)
        check(not frame["exact"] and frame["undecided"] > 0 and shown.startswith("NOT exact:") and flagged
              and abs(frame["undecided"] - es_undecided) <= 0.02 * es_undecided + 2,
              f"a picture that is not exact says so: '{shown}' ({es_undecided} undecided natively on ES)")

        # A typed formula's identifiers become its sliders, as in the viewer (a known one keeps
        # its value and range, a new one starts at 1 in [0, 2]), and the ones it no longer names
        # go: the page's scene file loads natively.
        typed = page_calls(driver, "window.surfcastPage.setFormula('x^2 + y^2 + z^2 - r')")
        settle(driver)
        frame, rgb, _ = rendered(driver)
        typed_file = os.path.join(out, "typed.toml")
        save_scene(driver, typed_file)
        w, h, ref = native(surfcast, os.path.join(out, "typed-cpu.png"), typed_file, "--size", f"{SIZE}x{SIZE}")
        share = agreement(rgb, ref)
        sliders = page_calls(driver, "Array.from(document.querySelectorAll('#parameters input')).map(i => i.id)")
        r = typed["parameters"][0] if typed["ok"] and len(typed["parameters"]) == 1 else {}
        check(r.get("name") == "r" and r["min"] <= r["value"] <= r["max"] and sliders == ["param-r"]
              and share >= MIN_AGREEMENT,
              f"a typed formula's parameter r gets the only slider (the range an earlier scene gave r, else 1 in "
              f"[0, 2]); its scene file renders natively alike "
              f"({100 * share:.2f}% within {CHANNEL_TOLERANCE}/255; parameters {typed.get('parameters')}, sliders "
              f"{sliders})")

        # A typo keeps the last good surface.
        page_calls(driver, f"window.surfcastPage.openGallery('cayley-cubic', {SIZE})")
        _, before, _ = rendered(driver)
        toml_before = page_calls(driver, "window.surfcastPage.sceneToml()")
        bad = page_calls(driver, "window.surfcastPage.setFormula('x^2 + y^2 + * z')")
        shown = page_calls(driver, "document.getElementById('formula-error').textContent")
        invalid = page_calls(driver, "document.getElementById('formula').getAttribute('aria-invalid')")
        rgba = page_calls(driver, "window.surfcastPage.pixels()")  # as the user sees it, no frame asked for
        kept = [bytes(rgba[i:i + 3]) for i in range(0, len(rgba), 4)]
        _, after, _ = rendered(driver)
        check(not bad["ok"] and bad.get("column") == 13 and "^" in shown and invalid == "true",
              f"a bad formula is refused at its column (column {bad.get('column')}: {bad.get('error')})")
        check(kept == before and after == before and page_calls(driver, "window.surfcastPage.sceneToml()") == toml_before,
              "the last good surface stays on the canvas and in the scene")

        # A share link of a turned view reproduces it in a fresh page.
        page_calls(driver, f"window.surfcastPage.openGallery('kummer-quartic', {SIZE})")
        page_calls(driver, "window.surfcastPage.rotate(40, 15)")
        _, turned, _ = rendered(driver)
        turned_toml = page_calls(driver, "window.surfcastPage.sceneToml()")
        link = page_calls(driver, "window.surfcastPage.shareLink()")
        png = base64.b64decode(driver.execute_async_script(
            "const done = arguments[0]; window.surfcastPage.savedPngBase64().then(done)"))
        saved = os.path.join(out, "saved.png")
        open(saved, "wb").write(png)
        open_page(driver, link)
        _, shared, _ = rendered(driver)
        check(page_calls(driver, "window.surfcastPage.sceneToml()") == turned_toml and shared == turned,
              f"a share link ({len(link)} characters) opens the same scene and pixels")
        w, h, from_png = native(surfcast, os.path.join(out, "from-saved.png"), "--from", saved)
        share = agreement(turned, from_png)
        check((w, h) == (SIZE, SIZE) and share >= MIN_AGREEMENT,
              f"surfcast render --from the saved PNG reproduces the turned view ({100 * share:.2f}% within "
              f"{CHANNEL_TOLERANCE}/255)")

        # A drag and two wheel steps on the canvas, as a mouse gives them: the view turns and
        # zooms toward the point under the cursor, and the CPU renderer draws the page's scene
        # file of it alike.
        page_calls(driver, f"window.surfcastPage.openGallery('barth-sextic', {SIZE})")
        toml_before = page_calls(driver, "window.surfcastPage.sceneToml()")
        driver.execute_script("""
            const c = document.getElementById('picture'), r = c.getBoundingClientRect();
            const at = (x, y) => ({clientX: r.left + x * r.width, clientY: r.top + y * r.height, pointerId: 1,
                                   bubbles: true});
            c.dispatchEvent(new PointerEvent('pointerdown', at(0.5, 0.5)));
            c.dispatchEvent(new PointerEvent('pointermove', at(0.6, 0.55)));
            c.dispatchEvent(new PointerEvent('pointerup', at(0.6, 0.55)));
        """)
        toml_dragged = page_calls(driver, "window.surfcastPage.sceneToml()")
        driver.execute_script("""
            const c = document.getElementById('picture'), r = c.getBoundingClientRect();
            const at = (x, y) => ({clientX: r.left + x * r.width, clientY: r.top + y * r.height, bubbles: true});
            for (let i = 0; i < 2; i++)
              c.dispatchEvent(new WheelEvent('wheel', Object.assign(at(0.55, 0.45), {deltaY: -100, cancelable: true})));
        """)
        settle(driver)  # the view rests: the full-resolution frame
        rested = page_calls(driver, "document.getElementById('picture').width")
        _, moved, _ = rendered(driver)
        toml_after = page_calls(driver, "window.surfcastPage.sceneToml()")
        scene_file = os.path.join(out, "moved.toml")
        open(scene_file, "w").write(toml_after)
        w, h, ref = native(surfcast, os.path.join(out, "moved-cpu.png"), scene_file, "--size", f"{SIZE}x{SIZE}")
        share = agreement(moved, ref)
        check(toml_dragged != toml_before and toml_after != toml_dragged and rested == 512 and share >= MIN_AGREEMENT,
              f"a drag and two wheel steps turn and zoom the view (at rest 512x512 again); the CPU renderer's "
              f"image of the page's scene: {100 * share:.2f}% within {CHANNEL_TOLERANCE}/255")

        # A pinch, as a touch screen gives it (two pointers moving apart): the view zooms in,
        # SURFER's way (the clip ball shrinks about the point between the fingers).
        def radius(toml):  # [clip]'s radius in the page's scene file
            return float(re.search(r"^\[clip\]\n(?:.*\n)*?radius = (\S+)", toml, re.M).group(1))
        page_calls(driver, f"window.surfcastPage.openGallery('kummer-quartic', {SIZE})")
        radius_before = radius(page_calls(driver, "window.surfcastPage.sceneToml()"))
        driver.execute_script("""
            const c = document.getElementById('picture'), r = c.getBoundingClientRect();
            const at = (id, x, y) => ({clientX: r.left + x * r.width, clientY: r.top + y * r.height, pointerId: id,
                                       pointerType: 'touch', isPrimary: id === 1, bubbles: true});
            c.dispatchEvent(new PointerEvent('pointerdown', at(1, 0.45, 0.5)));
            c.dispatchEvent(new PointerEvent('pointerdown', at(2, 0.55, 0.5)));
            for (let i = 1; i <= 4; i++) {
              c.dispatchEvent(new PointerEvent('pointermove', at(1, 0.45 - 0.05 * i, 0.5)));
              c.dispatchEvent(new PointerEvent('pointermove', at(2, 0.55 + 0.05 * i, 0.5)));
            }
            c.dispatchEvent(new PointerEvent('pointerup', at(1, 0.25, 0.5)));
            c.dispatchEvent(new PointerEvent('pointerup', at(2, 0.75, 0.5)));
        """)
        settle(driver)
        radius_after = radius(page_calls(driver, "window.surfcastPage.sceneToml()"))
        check(radius_after < 0.6 * radius_before,
              f"a pinch spreading two fingers fivefold zooms in: clip radius {radius_before:.4g} -> {radius_after:.4g}")

        # A SURFER file as a drop on the picture gives it (openSceneText is the drop's handler).
        jsurf = os.path.join(os.path.dirname(__file__), "..", "data", "rotated.jsurf")
        text = open(jsurf, encoding="utf-8").read()
        opened = driver.execute_script(f"return window.surfcastPage.openSceneText(arguments[0], 'rotated.jsurf', {SIZE})",
                                       text)
        _, dropped, _ = rendered(driver)
        w, h, ref = native(surfcast, os.path.join(out, "rotated-cpu.png"), jsurf, "--size", f"{SIZE}x{SIZE}")
        share = agreement(dropped, ref)
        check(opened["ok"] and share >= MIN_AGREEMENT,
              f"a dropped .jsurf (SURFER's rotated view): {100 * share:.2f}% of the pixels within {CHANNEL_TOLERANCE}/255 "
              f"of `surfcast render rotated.jsurf --renderer cpu`")

        # A malformed file dropped: its error in the status line, the scene kept.
        kept_toml = page_calls(driver, "window.surfcastPage.sceneToml()")
        bad_file = open(os.path.join(os.path.dirname(__file__), "..", "data", "malformed.jsurf"), encoding="utf-8").read()
        refused = driver.execute_script("return window.surfcastPage.openSceneText(arguments[0], 'malformed.jsurf', 96)",
                                        bad_file)
        shown = page_calls(driver, "document.getElementById('status').textContent")
        check(not refused["ok"] and shown.startswith("malformed.jsurf:3: ")
              and page_calls(driver, "window.surfcastPage.sceneToml()") == kept_toml,
              f"a malformed .jsurf is refused in the status line ({shown[:80]}), the scene kept")

        # Several surfaces, colours and opacity set on the page, against the CPU renderer's
        # image of the scene file the page describes.
        page_calls(driver, f"window.surfcastPage.openGallery('cayley-cubic', {SIZE})")
        added = page_calls(driver, "window.surfcastPage.addSurface('x^2 + y^2 + z^2 - 1.2')")
        settle(driver)
        look = page_calls(driver, "window.surfcastPage.setLook(0, '#ff8000', '#0080ff', 0.5)")
        frame, layered, _ = rendered(driver)
        scene_file = os.path.join(out, "layered.toml")
        save_scene(driver, scene_file)
        w, h, ref = native(surfcast, os.path.join(out, "layered-cpu.png"), scene_file, "--size", f"{SIZE}x{SIZE}")
        share = agreement(layered, ref)
        check(added["ok"] and len(added["surfaces"]) == 2 and look["ok"] and frame["exact"] and share >= MIN_AGREEMENT,
              f"two surfaces, one at opacity 0.5 in new colours: {100 * share:.2f}% of the pixels within "
              f"{CHANNEL_TOLERANCE}/255 of the CPU renderer's image of the page's scene")

        # Threads, where the server isolates the page: the same pictures (the repair's answers
        # do not depend on how the rays are shared out).
        isolated = serve(root, isolate=True)
        open_page(driver, f"http://127.0.0.1:{isolated.server_address[1]}/index.html")
        threads = page_calls(driver, "window.surfcastPage.threads()")
        same = True
        for name in ("endrass-octic", "togliatti-family"):
            page_calls(driver, f"window.surfcastPage.openGallery('{name}', {SIZE})")
            frame, rgb, _ = rendered(driver)
            same = same and rgb == single_thread[name] and frame["repaired"] > 0
        isolated.shutdown()
        check(threads > 1 and same, f"on {threads} threads (a cross-origin isolated page) the same pixels as on one, "
              "with rays repaired")
        open_page(driver, url)

        # The figure at 512x512 (the page's full resolution).
        page_calls(driver, f"window.surfcastPage.openGallery('barth-sextic', {SIZE})")
        frames = [page_calls(driver, "window.surfcastPage.render(512)") for _ in range(3)]
        best = min(f["ms"] for f in frames)
        repaired = 100.0 * frames[-1]["repaired"] / max(1, frames[-1]["rays"])
        print(f"figures: barth-sextic 512x512 frame {best:.0f} ms (best of 3), {repaired:.4f}% of the rays repaired "
              f"in WebAssembly, load to first picture {first_ms:.0f} ms")
    finally:
        driver.quit()
        httpd.shutdown()
    if failures:
        print(f"page_test: {len(failures)} check(s) failed")
        return 1
    print("page_test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
