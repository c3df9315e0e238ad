"""The Python package against the surfcast command and against itself (scripts/test runs it
after ctest, in a venv of its own under build/, with the package installed by pip).

SURFCAST_CLI names the command built from the same tree; SURFCAST_TESTS the tests folder;
SURFCAST_TEST_ALL=1 (scripts/test-python) makes the tests that need Debian's
python3-openimageio and nbclient fail, not skip, where those are missing.
"""

import os
import resource
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import surfcast

CLI = os.environ.get("SURFCAST_CLI", "surfcast")
TESTS = os.environ.get("SURFCAST_TESTS", os.path.join(os.path.dirname(__file__), ".."))
SIZE = (64, 48)


@pytest.fixture(scope="module")
def gpu():
    return surfcast.Renderer()


@pytest.fixture(scope="module")
def cpu():
    return surfcast.Renderer(backend="cpu")


def cli_png(tmp_path, name, renderer, size, extra=()):
    out = tmp_path / ("%s-%s.png" % (name, renderer))
    subprocess.run([CLI, "render", name, "--renderer", renderer, "--size", "%dx%d" % size, "-o", str(out), *extra],
                   check=True, capture_output=True)
    return out


def read_png(path):
    """The RGBA bytes of a PNG the package wrote or the CLI wrote, through the package itself
    would be circular: decoded here with zlib, as PNG's spec says (8-bit RGBA, no interlace)."""
    import struct
    import zlib
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            assert (depth, color) == (8, 6)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * 4
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 4] if i >= 4 else 0
            b = prev[i]
            c = prev[i - 4] if i >= 4 else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return np.frombuffer(b"".join(rows), dtype=np.uint8).reshape(height, width, 4)


# --- gallery and scenes -------------------------------------------------------------------

def test_gallery_lists_names_and_degrees():
    entries = surfcast.gallery()
    assert len(entries) == 55
    by_name = {e.name: e for e in entries}
    assert by_name["barth-sextic"].degree == 6
    assert by_name["sarti-dodecic"].degree == 12
    assert by_name["sphere"].degree == 2
    assert by_name["barth-unit-sphere"].degree == 6  # the highest of its two surfaces
    assert all(e.title for e in entries)


def test_scene_from_a_formula_with_params_clip_and_camera():
    s = surfcast.Scene(formula="x^2+y^2+z^2-a", params={"a": 2.0}, clip=3.0,
                       camera={"eye": (0, 0, 9), "fov": 25})
    assert s.degree == 2
    assert s.params["a"] == 2.0
    assert s.clip.radius == 3.0 and s.clip.shape == "sphere"
    assert s.camera.eye == (0.0, 0.0, 9.0) and s.camera.fov == 25.0
    s.params["a"] = 1.5
    assert dict(s.params) == {"a": 1.5}
    s.camera.target = (0.1, 0.2, 0.3)
    assert s.camera.target == (0.1, 0.2, 0.3)
    s.camera.ortho_height = 4.0
    assert s.camera.orthographic
    s.clip = {"shape": "box", "half_extent": (1, 2, 3)}
    assert s.clip.shape == "box" and s.clip.half_extent == (1.0, 2.0, 3.0)


def test_materials_lights_background_change_the_picture(gpu):
    s = surfcast.Scene.gallery("sphere")
    before = gpu.render(s, size=SIZE)
    s.materials["front"].color = (0.1, 0.9, 0.1)
    s.background = (1, 1, 1)
    s.lights = [surfcast.Light((0, 0, 1), (1, 1, 1))]
    assert len(s.lights) == 1 and s.lights[0].direction == (0.0, 0.0, 1.0)
    after = gpu.render(s, size=SIZE)
    assert s.background == (1.0, 1.0, 1.0, 1.0)
    assert (after[0, 0, :3] == 255).all()  # the corner is background
    centre = after[SIZE[1] // 2, SIZE[0] // 2]
    assert centre[1] > centre[0] and centre[1] > centre[2]  # green now
    assert not np.array_equal(before, after)
    with pytest.raises(ValueError):
        s.lights = [surfcast.Light((0, 0, 1))] * 10  # at most 9 (surf has nine)


def test_save_and_load_round_trip(tmp_path):
    s = surfcast.Scene.gallery("barth-sextic")
    s.params["a"] = 0.8
    s.camera.eye = (1, 2, 7)
    path = tmp_path / "b.toml"
    s.save(path)
    t = surfcast.Scene.load(path)
    assert t.formula == s.formula and t.params["a"] == 0.8 and t.camera.eye == (1.0, 2.0, 7.0)
    assert t.to_toml() == s.to_toml()


def test_name_title_copy():
    s = surfcast.Scene.gallery("barth-sextic")
    assert s.name == "barth-sextic" and "Barth" in s.title
    t = s.copy()
    t.name, t.title = "mine", "My surface"
    t.params["a"] = 0.7
    assert (s.name, t.name, t.title) == ("barth-sextic", "mine", "My surface")
    assert s.params["a"] != 0.7  # the copy is independent
    assert repr(t) == "surfcast.Scene('mine', degree 6)"


def test_jsurf_files_load():
    s = surfcast.Scene.load(os.path.join(TESTS, "data", "barth.jsurf"))
    assert s.degree == 6
    assert s.camera.pixel_grid == "corners"  # jsurf's: pixel x at x / (W - 1) of the view


def test_pixel_grid_changes_the_picture(gpu):
    s = surfcast.Scene.load(os.path.join(TESTS, "data", "barth.jsurf"))
    corners = gpu.render(s, size=SIZE)
    s.camera = {"pixel_grid": "centers"}
    assert s.camera.pixel_grid == "centers"
    centers = gpu.render(s, size=SIZE)
    assert (corners != centers).any()  # the view widened by W / (W - 1) on jsurf's grid
    with pytest.raises(ValueError, match="pixel_grid 'middle'"):
        s.camera = {"pixel_grid": "middle"}


# --- rendering ----------------------------------------------------------------------------

def test_render_returns_rgba_uint8(gpu):
    image = gpu.render(surfcast.Scene.gallery("barth-sextic"), size=SIZE)
    assert image.shape == (SIZE[1], SIZE[0], 4) and image.dtype == np.uint8
    assert isinstance(image, np.ndarray) and isinstance(image, surfcast.Image)
    assert (image[..., 3] == 255).all()
    assert len(np.unique(image.reshape(-1, 4), axis=0)) > 50  # shaded, not flat
    assert gpu.description.startswith("gpu: ")


@pytest.mark.parametrize("name", ["sphere", "barth-sextic", "endrass-octic", "kummer-quartic", "sarti-dodecic",
                                  "torus-villarceau-plane"])
@pytest.mark.parametrize("backend", ["gpu", "cpu"])
def test_arrays_equal_the_cli_png_byte_for_byte(tmp_path, gpu, cpu, name, backend):
    renderer = gpu if backend == "gpu" else cpu
    array = renderer.render(surfcast.Scene.gallery(name), size=SIZE)
    png = read_png(cli_png(tmp_path, name, backend, SIZE))
    assert np.array_equal(array, png)


def test_aovs_depth_position_normal(gpu, cpu):
    s = surfcast.Scene.gallery("sphere")
    for renderer in (gpu, cpu):
        aov = renderer.render(s, size=SIZE, aov=("depth", "position", "normal"))
        assert set(aov) == {"depth", "position", "normal"}
        assert aov["depth"].shape == (SIZE[1], SIZE[0]) and aov["depth"].dtype == np.float32
        assert aov["position"].shape == (SIZE[1], SIZE[0], 3) and aov["normal"].dtype == np.float32
        hit = ~np.isnan(aov["depth"])
        assert 0 < hit.sum() < hit.size
        assert np.isnan(aov["position"][~hit]).all()
        # The unit sphere: |position| = 1 and the normal is the position, where it is hit.
        radius = np.linalg.norm(aov["position"][hit], axis=1)
        assert np.abs(radius - 1).max() < 1e-3
        assert np.abs(aov["normal"][hit] - aov["position"][hit]).max() < 2e-3
    a = gpu.render(s, size=SIZE, aov="depth")["depth"]
    b = cpu.render(s, size=SIZE, aov="depth")["depth"]
    both = ~np.isnan(a) & ~np.isnan(b)
    assert np.abs(a[both] - b[both]).max() < 1e-3


@pytest.mark.parametrize("name", ["barth-sextic", "sarti-dodecic"])
@pytest.mark.parametrize("backend", ["gpu", "cpu"])
def test_aovs_equal_the_cli_exr(tmp_path, gpu, cpu, name, backend):
    # scripts/test-python sets SURFCAST_TEST_ALL=1 (it installs python3-openimageio): there it runs, never skips.
    oiio = __import__("OpenImageIO") if os.environ.get("SURFCAST_TEST_ALL") == "1" else pytest.importorskip(
        "OpenImageIO")
    exr = tmp_path / "s.exr"
    subprocess.run([CLI, "render", name, "--renderer", backend, "--size", "%dx%d" % SIZE, "--aov",
                    "depth,position,normal", "-o", str(exr)], check=True, capture_output=True)
    buf = oiio.ImageBuf(str(exr))
    pixels = buf.get_pixels(oiio.FLOAT)
    names = list(buf.spec().channelnames)  # EXR keeps channels sorted by name: look them up

    def channels(*wanted):
        return pixels[..., [names.index(n) for n in wanted]]

    renderer = gpu if backend == "gpu" else cpu
    aov = renderer.render(surfcast.Scene.gallery(name), size=SIZE, aov=("depth", "position", "normal"))
    np.testing.assert_array_equal(channels("Z")[..., 0], aov["depth"])
    np.testing.assert_array_equal(channels("P.x", "P.y", "P.z"), aov["position"])
    np.testing.assert_array_equal(channels("N.x", "N.y", "N.z"), aov["normal"])


@pytest.mark.parametrize("backend", ["gpu", "cpu"])
def test_cli_roots_aov_holds_every_crossing(tmp_path, backend):
    # Two concentric spheres, translucent: the centre ray crosses the outer (surface 0), the inner
    # (1), the inner and the outer, in that order. (The roots channels were once written as zeros
    # and no test looked at their values.)
    oiio = __import__("OpenImageIO") if os.environ.get("SURFCAST_TEST_ALL") == "1" else pytest.importorskip(
        "OpenImageIO")
    exr = tmp_path / "two.exr"
    subprocess.run([CLI, "render", "--formula", "x^2+y^2+z^2-1", "--formula", "x^2+y^2+z^2-0.25", "--opacity", "0.5",
                    "--layers", "4", "--aov", "roots", "--renderer", backend, "--size", "33x33", "-o", str(exr)],
                   check=True, capture_output=True)
    buf = oiio.ImageBuf(str(exr))
    pixels = buf.get_pixels(oiio.FLOAT)
    names = list(buf.spec().channelnames)
    z = pixels[16, 16, [names.index("Z%d" % k) for k in range(4)]]
    surface = pixels[16, 16, [names.index("S%d" % k) for k in range(4)]]
    assert list(surface) == [0, 1, 1, 0]
    assert np.all(np.isfinite(z)) and np.all(np.diff(z) > 0.1)
    # Radii 1 and 0.5 about the centre: the crossings are symmetric about the middle one.
    assert abs((z[0] + z[3]) - (z[1] + z[2])) < 1e-3 and abs((z[3] - z[0]) - 2 * (z[2] - z[1])) < 1e-2
    corner = pixels[0, 0, [names.index("Z%d" % k) for k in range(4)]]
    assert np.all(np.isnan(corner))  # a miss: no crossing


def test_turntable_and_animate_yield_frames(gpu):
    s = surfcast.Scene.gallery("barth-sextic")
    frames = list(gpu.turntable(s, 4, size=(32, 32)))
    assert len(frames) == 4 and all(f.shape == (32, 32, 4) for f in frames)
    assert not np.array_equal(frames[0], frames[1])
    assert s.camera.eye == surfcast.Scene.gallery("barth-sextic").camera.eye  # the scene is not turned
    anim = list(gpu.animate(s, "a", 0.5, 1.0, 3, size=(32, 32)))
    assert len(anim) == 3 and not np.array_equal(anim[0], anim[2])
    assert np.array_equal(anim[2], gpu.render(s, size=(32, 32)))  # a = 1.0, the scene's value


def test_write_png_records_the_scene_for_render_from(tmp_path, gpu):
    s = surfcast.Scene.gallery("kummer-quartic")
    s.params["a"] = 0.6  # not its default: --from must take it from the metadata
    image = gpu.render(s, size=SIZE)
    path = tmp_path / "k.png"
    surfcast.write_png(path, image, scene=s)
    assert np.array_equal(read_png(path), image)
    meta = surfcast.read_metadata(path)
    assert meta["surfcast:size"] == "%dx%d" % SIZE and "surfcast:scene" in meta
    again = tmp_path / "again.png"
    subprocess.run([CLI, "render", "--from", str(path), "-o", str(again)], check=True, capture_output=True)
    assert np.array_equal(read_png(again), image)


def test_repr_png_for_jupyter(gpu):
    image = gpu.render(surfcast.Scene.gallery("sphere"), size=(16, 16))
    assert image._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    assert surfcast.Scene.gallery("sphere")._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"


# --- errors -------------------------------------------------------------------------------

def test_formula_error_has_column_message_and_caret():
    with pytest.raises(surfcast.FormulaError) as info:
        surfcast.Scene(formula="x^2 + y^2 + * z")
    e = info.value
    assert e.column == 13 and "missing operand" in e.message
    lines = str(e).splitlines()
    assert lines[1].strip() == "x^2 + y^2 + * z" and lines[2].rstrip().endswith("^")
    assert isinstance(e, ValueError)
    s = surfcast.Scene.gallery("sphere")
    with pytest.raises(surfcast.FormulaError):
        s.formula = "x^2 +"
    assert s.formula == "x^2+y^2+z^2-1" or s.degree == 2  # the last good formula stays


def test_scene_error_has_file_and_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('formula = "x^2+y^2+z^2-1"\n[clip]\nradius = "big"\n')
    with pytest.raises(surfcast.SceneError) as info:
        surfcast.Scene.load(bad)
    assert info.value.file == str(bad) and info.value.line == 3
    with pytest.raises(surfcast.SceneError):
        surfcast.Scene.load(os.path.join(TESTS, "data", "malformed.jsurf"))
    with pytest.raises(OSError):
        surfcast.Scene.load(tmp_path / "missing.toml")
    with pytest.raises(ValueError, match="no-such-surface"):
        surfcast.Scene.gallery("no-such-surface")


def test_no_context_error_lists_the_backends_tried():
    code = textwrap.dedent("""
        import surfcast
        try:
            surfcast.Renderer(gl="egl")
        except surfcast.NoContextError as e:
            print("BACKENDS", len(e.backends), e)
    """)
    env = dict(os.environ, __EGL_VENDOR_LIBRARY_FILENAMES="/nonexistent")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.startswith("BACKENDS") and "EGL" in out


def test_bad_sizes_cameras_and_names_are_value_errors(gpu):
    s = surfcast.Scene.gallery("sphere")
    for size in [(0, 10), (10, 20000), "big", (1, 2, 3)]:
        with pytest.raises(ValueError):
            gpu.render(s, size=size)
    with pytest.raises(ValueError):
        gpu.render(s, size=SIZE, aa=9)
    with pytest.raises(ValueError):
        gpu.render(s, size=SIZE, aov=("depth", "colour"))
    with pytest.raises(ValueError):
        surfcast.Renderer(backend="vulkan")
    with pytest.raises(ValueError):
        surfcast.Scene(formula="")
    t = s.copy()
    t.camera.eye = t.camera.target  # eye on the target: no view direction
    with pytest.raises(ValueError, match="camera"):
        gpu.render(t, size=SIZE)
    with pytest.raises(ValueError):
        s.camera = {"eye": (1, 2)}
    with pytest.raises(ValueError):
        s.clip = -1.0
    with pytest.raises(TypeError):
        gpu.render("sphere", size=SIZE)


# --- two renderers, memory ----------------------------------------------------------------

def test_two_renderers_in_one_thread_and_in_two(gpu):
    import threading
    s = surfcast.Scene.gallery("torus")
    a = gpu.render(s, size=SIZE)
    other = surfcast.Renderer()
    b = other.render(s, size=SIZE)
    c = gpu.render(s, size=SIZE)
    assert np.array_equal(a, b) and np.array_equal(a, c)
    del other  # its context goes; the first renderer's stays usable
    assert np.array_equal(gpu.render(s, size=SIZE), a)
    results = {}

    def work(key):
        results[key] = surfcast.Renderer().render(s, size=SIZE)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(results[k], a) for k in range(2))


def test_one_renderer_from_other_threads_one_call_at_a_time(gpu):
    # Issue 36: from a second thread the GPU renderer returned an all-zero image (its EGL
    # context was current in the first thread).
    import threading
    s = surfcast.Scene.gallery("torus")
    a = gpu.render(s, size=SIZE)
    assert a[..., 3].max() == 255  # the torus is drawn
    for renderer in (gpu, surfcast.Renderer(backend="cpu")):
        want = renderer.render(s, size=SIZE)
        got = []
        for _ in range(3):
            t = threading.Thread(target=lambda: got.append(renderer.render(s, size=SIZE)))
            t.start()
            t.join()
        assert len(got) == 3 and all(np.array_equal(g, want) for g in got)
        assert np.array_equal(renderer.render(s, size=SIZE), want)  # and back in this thread


def test_one_renderer_from_two_threads_at_once_is_serialised(gpu):
    # Issue 36: two threads on one renderer at once gave NoContextError and wrong frames (GPU),
    # or 5 wrong frames of 30 (CPU). Each thread renders its own parameter value.
    import threading
    for renderer in (gpu, surfcast.Renderer(backend="cpu")):
        scenes = [surfcast.Scene.gallery("torus") for _ in range(2)]
        scenes[1].params["r"] = 0.25
        want = [renderer.render(sc, size=SIZE) for sc in scenes]
        assert not np.array_equal(want[0], want[1])
        got, errors = {0: [], 1: []}, []

        def work(k):
            try:
                for _ in range(8):
                    got[k].append(renderer.render(scenes[k], size=SIZE))
            except Exception as e:  # noqa: BLE001 -- any error fails the test below
                errors.append(e)

        threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert errors == []
        for k in range(2):
            assert len(got[k]) == 8 and all(np.array_equal(g, want[k]) for g in got[k])


def test_osmesa_and_egl_renderers_side_by_side_die_in_any_order():
    # Issue 36: creating and deleting an OSMesa renderer broke a live EGL renderer ("column-pass
    # framebuffer is incomplete" at its next new size): the GL entry points were the last
    # context's.
    s = surfcast.Scene.gallery("barth-sextic")
    egl = surfcast.Renderer(gl="egl")
    a = egl.render(s, size=SIZE)
    osm = surfcast.Renderer(gl="osmesa")
    b = osm.render(s, size=SIZE)
    assert np.array_equal(egl.render(s, size=(40, 24)), surfcast.Renderer(gl="egl").render(s, size=(40, 24)))
    del osm
    assert np.array_equal(egl.render(s, size=(48, 40)), egl.render(s, size=(48, 40)))
    assert np.array_equal(egl.render(s, size=SIZE), a)
    osm = surfcast.Renderer(gl="osmesa")
    del egl
    assert np.array_equal(osm.render(s, size=SIZE), b)
    assert np.abs(a.astype(int) - b.astype(int)).max() <= 1  # the same picture through both


def test_unknown_or_bad_parameter_names_are_value_errors():
    s = surfcast.Scene.gallery("torus")
    for name in ("zzz", "", "x", "RR"):
        with pytest.raises(ValueError, match="has no parameter"):
            s.params[name] = 1.0
        with pytest.raises(ValueError, match="has no parameter"):
            s.params = {name: 1.0}
    with pytest.raises(ValueError, match="finite"):
        s.params["r"] = float("nan")
    assert sorted(s.params) == ["R", "r"]
    assert surfcast.Scene(formula="x^2+y^2+z^2-a", params={"a": 2}).params["a"] == 2
    with pytest.raises(ValueError, match="has no parameter"):
        surfcast.Scene(formula="x^2+y^2+z^2-a", params={"b": 2})


def test_a_render_too_big_for_memory_is_refused_before_it_allocates(cpu):
    # Issue 36: the estimate against 3/4 of physical memory (or ulimit -v, or the container's).
    s = surfcast.Scene.gallery("sphere")
    with pytest.raises(MemoryError, match="this render needs about .* over the limit"):
        cpu.render(s, size=(16384, 16384), aa=8)


def test_memory_stays_flat_over_200_frames(gpu):
    s = surfcast.Scene.gallery("barth-sextic")

    def rss_mb():
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0

    for _ in range(10):
        gpu.render(s, size=(128, 128))
    after10 = rss_mb()
    for _ in range(190):
        gpu.render(s, size=(128, 128))
    after200 = rss_mb()
    print("peak RSS after 10 frames %.1f MB, after 200 %.1f MB" % (after10, after200))
    assert after200 - after10 < 8.0


# --- the examples -------------------------------------------------------------------------

@pytest.mark.parametrize("example, output", [("parameter_sweep.py", "sheet.png"),
                                             ("depth_and_normals.py", "k")])
def test_examples_run(tmp_path, example, output):
    script = os.path.join(TESTS, "..", "examples", example)
    done = subprocess.run([sys.executable, script, str(tmp_path / output)], capture_output=True, text=True,
                          check=True)
    written = [p for p in tmp_path.iterdir() if p.suffix == ".png"]
    assert written, done.stdout
    image = read_png(written[0])
    assert image.shape[0] > 100 and len(np.unique(image.reshape(-1, 4), axis=0)) > 50


def test_notebook_runs(tmp_path, monkeypatch):
    """examples/surfcast.ipynb, every cell, on a kernel of this interpreter (nbclient: Debian's
    python3-nbclient and python3-ipykernel, which scripts/test-python installs)."""
    import json
    nbformat = __import__("nbformat") if os.environ.get("SURFCAST_TEST_ALL") == "1" else pytest.importorskip("nbformat")
    from nbclient import NotebookClient
    # A kernel spec for this venv's interpreter (Debian's "python3" kernel is /usr/bin/python3).
    spec = tmp_path / "kernels" / "surfcast-test"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "surfcast test", "language": "python"}))
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path))
    nb = nbformat.read(os.path.join(TESTS, "..", "examples", "surfcast.ipynb"), as_version=4)
    NotebookClient(nb, timeout=120, kernel_name="surfcast-test").execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.outputs]
    assert any("image/png" in o.get("data", {}) for o in outputs)
    assert any("missing operand" in o.get("text", "") for o in outputs)


def test_singular_points_as_a_structured_array_and_the_curves():
    """Scene.singular_points(): the same search as `surfcast singular` (core/singular_scene.h)."""
    cayley = surfcast.Scene.gallery("cayley-cubic").singular_points()
    p = cayley.points
    assert p.dtype.names == ("x", "y", "z", "kind", "f_bound", "proven")
    assert len(p) == 4 and cayley.complete and cayley.undecided == 0 and cayley.curves == []
    assert list(p["kind"]) == ["node"] * 4 and p["proven"].all() and (p["f_bound"] < 1e-9).all()
    assert np.allclose(np.abs(np.stack([p["x"], p["y"], p["z"]], axis=1)), 1.0, atol=1e-12)
    assert (p["x"] * p["y"] * p["z"] < 0).all()  # (1, 1, -1) and its sign changes of two coordinates
    assert cayley.summary.startswith("4 singular points: 4 nodes")
    # Cusps: classified, not proven; a curve: its boxes.
    cusps = surfcast.Scene.gallery("zitrus").singular_points()
    assert list(cusps.points["kind"]) == ["cusp", "cusp"] and not cusps.points["proven"].any()
    assert np.allclose(np.abs(cusps.points["y"]), 0.5, atol=1e-9) and cusps.undecided == 2
    roman = surfcast.Scene.gallery("steiner-roman").singular_points(depth=9)
    assert len(roman.points) == 0 and len(roman.curves) == 1 and len(roman.curves[0]["centres"]) > 100
    # The parameters' values count: a cone's node, then a hyperboloid's none.
    s = surfcast.Scene("x^2+y^2-z^2+a", params={"a": 0.0})
    assert len(s.singular_points().points) == 1
    s.params["a"] = 0.5
    assert len(s.singular_points().points) == 0
    with pytest.raises(ValueError, match="depth"):
        s.singular_points(depth=2)
