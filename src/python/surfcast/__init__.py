"""Surfcast: exact pictures of real algebraic surfaces f(x, y, z) = 0, as numpy arrays.

    >>> import surfcast
    >>> scene = surfcast.Scene.gallery("barth-sextic")
    >>> image = surfcast.Renderer().render(scene, size=(256, 256))   # uint8, 256 x 256 x 4
    >>> surfcast.write_png("barth.png", image, scene=scene)          # surfcast render --from barth.png

The same C++ as the ``surfcast`` command: its gallery, its scene files (TOML and SURFER's
``.jsurf``), its renderers (the GPU one on a headless EGL or OSMesa context, certified: every
root decision checked against a rounding bound; the CPU one in double), so an array equals the
command's PNG byte for byte. See docs/python.md.
"""

import os as _os
import tempfile as _tempfile
from collections import namedtuple as _namedtuple
from collections.abc import MutableMapping as _MutableMapping

import numpy as _np

_here = _os.path.dirname(__file__)
# The gallery's scene files travel in the package (assets/); a source build uses the tree's.
if _os.path.isdir(_os.path.join(_here, "assets")):
    _os.environ.setdefault("SURFCAST_ASSETS", _os.path.join(_here, "assets"))

from . import _surfcast as _core  # noqa: E402
from ._errors import FormulaError, NoContextError, SceneError  # noqa: E402

Camera = _core.Camera
Clip = _core.Clip
Material = _core.Material
Light = _core.Light

__version__ = "0.1.0"
__all__ = ["gallery", "Scene", "Renderer", "Image", "write_png", "read_metadata", "Camera", "Clip", "Material",
           "Light", "FormulaError", "SceneError", "NoContextError", "GalleryEntry", "SingularPoints"]

GalleryEntry = _namedtuple("GalleryEntry", "name degree title")
SingularPoints = _namedtuple("SingularPoints", "points curves undecided complete summary")
_SINGULAR_DTYPE = _np.dtype([("x", "f8"), ("y", "f8"), ("z", "f8"), ("kind", "U10"), ("f_bound", "f8"),
                             ("proven", "?")])

_AOVS = ("depth", "position", "normal")
_BACKENDS = ("gpu", "cpu")
_GLS = ("auto", "egl", "osmesa")
_PRECISIONS = ("auto", "float", "double")


def gallery():
    """The gallery's surfaces: a list of GalleryEntry(name, degree, title), sorted by file."""
    return [GalleryEntry(*entry) for entry in _core.gallery()]


class _Params(_MutableMapping):
    """A scene's parameter values, by name; assignments change the scene."""

    def __init__(self, scene):
        self._scene = scene

    def __getitem__(self, name):
        return self._scene.params[name]

    def __setitem__(self, name, value):
        self._scene.set_params({name: float(value)})

    def __delitem__(self, name):
        raise TypeError("a scene's parameters cannot be removed, only given values")

    def __iter__(self):
        return iter(self._scene.params)

    def __len__(self):
        return len(self._scene.params)

    def __repr__(self):
        return repr(dict(self))


def _vec3(value, what):
    try:
        v = tuple(float(x) for x in value)
    except TypeError:
        raise ValueError("%s must be three numbers, not %r" % (what, value)) from None
    if len(v) != 3:
        raise ValueError("%s must be three numbers, not %r" % (what, value))
    return v


class Scene:
    """A surface f(x, y, z) = 0 with its parameters, camera, clip volume, materials and lights.

    ``Scene(formula="x^2+y^2+z^2-1", params={"a": 1}, clip=2.0, camera={"eye": (0, 0, 6)})``,
    ``Scene.gallery("barth-sextic")`` or ``Scene.load("file.toml" | "file.jsurf")``.
    A bad formula raises FormulaError, a bad scene file SceneError.
    """

    def __init__(self, formula=None, params=None, clip=None, camera=None, name=None, _scene=None):
        if _scene is None:
            if not isinstance(formula, str) or not formula.strip():
                raise ValueError("Scene: give a formula in x, y, z, e.g. Scene(formula='x^2+y^2+z^2-1')")
            _scene = _core._Scene(formula)
        self._s = _scene
        if name is not None:
            self._s.name = str(name)
        if params:
            self._s.set_params({str(k): float(v) for k, v in dict(params).items()})
        if clip is not None:
            self.clip = clip
        if camera is not None:
            self.camera = camera
        if formula is not None:
            self._s.check()  # a bad formula fails here, with its column

    @classmethod
    def gallery(cls, name):
        """The gallery surface ``name`` (see ``surfcast.gallery()``)."""
        return cls(_scene=_core._Scene.gallery(name))

    @classmethod
    def load(cls, path):
        """A scene file: TOML (Surfcast's) or ``.jsurf`` (SURFER's)."""
        return cls(_scene=_core._Scene.load(_os.fspath(path)))

    def copy(self):
        """An independent copy."""
        return Scene(_scene=self._s.copy())

    name = property(lambda self: self._s.name, lambda self, v: setattr(self._s, "name", str(v)))
    title = property(lambda self: self._s.title, lambda self, v: setattr(self._s, "title", str(v)))

    @property
    def formula(self):
        """The formula text; setting it checks it (FormulaError)."""
        return self._s.formula

    @formula.setter
    def formula(self, text):
        old = self._s.formula
        self._s.formula = str(text)
        try:
            self._s.check()
        except FormulaError:
            self._s.formula = old  # keep the last good formula, as the viewer does
            raise

    @property
    def params(self):
        """Parameter values by name: ``scene.params["a"] = 0.5`` changes the scene."""
        return _Params(self._s)

    @params.setter
    def params(self, values):
        self._s.set_params({str(k): float(v) for k, v in dict(values).items()})

    @property
    def camera(self):
        """The camera (eye, target, up, fov, ortho_height); changes to it change the scene."""
        return self._s.camera

    @camera.setter
    def camera(self, value):
        if isinstance(value, Camera):
            self._s.set_camera(value)
            return
        cam = self._s.camera
        for key, v in dict(value).items():
            if key in ("eye", "target", "up"):
                setattr(cam, key, _vec3(v, "camera." + key))
            elif key in ("fov", "ortho_height"):
                if not float(v) > 0:
                    raise ValueError("camera.%s must be positive, not %r" % (key, v))
                setattr(cam, key, float(v))
            elif key == "pixel_grid":
                cam.pixel_grid = str(v)
            else:
                raise ValueError("camera has eye, target, up, fov, ortho_height and pixel_grid, not %r" % key)

    @property
    def clip(self):
        """The clip volume (shape, center, radius, half_extent); changes to it change the scene."""
        return self._s.clip

    @clip.setter
    def clip(self, value):
        if isinstance(value, Clip):
            self._s.set_clip(value)
            return
        clip = self._s.clip
        if isinstance(value, (int, float)):
            value = {"shape": "sphere", "radius": value}
        for key, v in dict(value).items():
            if key == "radius":
                if not float(v) > 0:
                    raise ValueError("clip radius must be positive, not %r" % v)
                clip.radius = float(v)
            elif key in ("center", "half_extent"):
                setattr(clip, key, _vec3(v, "clip." + key))
            elif key == "shape":
                clip.shape = str(v)
            else:
                raise ValueError("clip has shape, center, radius and half_extent, not %r" % key)

    @property
    def materials(self):
        """{"front": Material, "back": Material}: the two sides' materials (changes stick)."""
        return {"front": self._s.front, "back": self._s.back}

    @property
    def lights(self):
        """The lights, a list of Light (a copy: assign a new list to change them; at most 9)."""
        return self._s.lights

    @lights.setter
    def lights(self, values):
        self._s.lights = [v if isinstance(v, Light) else Light(*v) for v in values]

    @property
    def background(self):
        """Background color (r, g, b, a) in 0..1."""
        return tuple(self._s.background)

    @background.setter
    def background(self, rgba):
        v = tuple(float(x) for x in rgba)
        if len(v) == 3:
            v += (1.0,)
        if len(v) != 4:
            raise ValueError("background must be (r, g, b) or (r, g, b, a), not %r" % (rgba,))
        self._s.background = v

    @property
    def degree(self):
        """The formula's degree (after expansion, with the parameters' values)."""
        return self._s.degree

    def singular_points(self, depth=12, timeout=None):
        """The first surface's real singular points inside the clip volume (``surfcast singular``).

        Returns ``SingularPoints(points, curves, undecided, complete, summary)``: ``points`` a
        structured numpy array with fields x, y, z (float64), kind ("node", "isolated", "cusp",
        "degenerate"), f_bound (|f| <= f_bound on the box that settles the point) and proven
        (a unique critical point of f proven in that box; False for cusps and worse, classified
        by the Hessian's rank but not provable); ``curves`` a list of dicts (boxes, low, high,
        centres) for non-isolated singular sets; ``undecided`` the count of points not proven;
        ``complete`` False where ``timeout`` seconds stopped the search (the arrays hold what
        was found). ``depth``: halvings of the search box at most (4..24).
        """
        if not 4 <= int(depth) <= 24:
            raise ValueError("depth must be 4 to 24, not %r" % (depth,))
        r = self._s.singular_points(int(depth), float(timeout or 0.0))
        points = _np.array([tuple(p) for p in r["points"]], dtype=_SINGULAR_DTYPE)
        return SingularPoints(points, r["curves"], r["undecided"], r["complete"], r["summary"])

    def save(self, path):
        """Writes the scene as a scene file (TOML) that ``Scene.load`` and ``surfcast render --scene`` read."""
        with open(_os.fspath(path), "w", encoding="utf-8") as f:
            f.write(self._s.to_toml())

    def to_toml(self):
        """The scene file text."""
        return self._s.to_toml()

    def _repr_png_(self):
        return _default_renderer().render(self, size=(256, 256))._repr_png_()

    def __repr__(self):
        return "surfcast.Scene(%r, degree %d)" % (self.name, self.degree)


class Image(_np.ndarray):
    """An H x W x 4 uint8 RGBA image (a numpy array) that Jupyter shows as a PNG."""

    def _repr_png_(self):
        with _tempfile.TemporaryDirectory() as tmp:
            path = _os.path.join(tmp, "image.png")
            write_png(path, self)
            with open(path, "rb") as f:
                return f.read()


def _size(size):
    try:
        w, h = (int(x) for x in size)
    except (TypeError, ValueError):
        raise ValueError("size must be (width, height), not %r" % (size,)) from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise ValueError("size %dx%d out of range: each side must be 1..16384" % (w, h))
    return w, h


class Renderer:
    """Renders scenes to numpy arrays, keeping its GL context and compiled programs across calls.

    backend: "gpu" (GLSL on a headless EGL or OSMesa context; certified with precision "auto")
    or "cpu" (the double-precision CPU renderer). gl: "auto" (EGL, then OSMesa), "egl" or
    "osmesa". precision: "auto", "float" or "double" (GPU only). NoContextError where no GL
    context can be made, listing what was tried.

    A renderer may be used from any thread; two calls at once on one renderer are serialised
    (the second waits and then draws its own image). Renderers in two threads each have their
    own context and draw side by side.
    """

    def __init__(self, backend="gpu", gl="auto", precision="auto"):
        for value, allowed, what in ((backend, _BACKENDS, "backend"), (gl, _GLS, "gl"),
                                     (precision, _PRECISIONS, "precision")):
            if value not in allowed:
                raise ValueError("%s must be one of %s, not %r" % (what, ", ".join(allowed), value))
        self._r = _core._Renderer(backend, gl, precision)
        self.backend = backend

    @property
    def description(self):
        """What renders: "cpu", or "gpu: EGL surfaceless, llvmpipe ... / 4.5 ..."."""
        return self._r.description

    def render(self, scene, size=(512, 512), aa=1, aov=None):
        """The scene as an H x W x 4 uint8 array (Image), byte for byte the CLI's PNG.

        aa: N x N samples per pixel (1..8). aov: names from "depth", "position", "normal": then a
        dict of float32 arrays (H x W, H x W x 3, NaN where the ray misses), the CLI's EXR channels.
        """
        if not isinstance(scene, Scene):
            raise TypeError("render takes a surfcast.Scene, not %s" % type(scene).__name__)
        w, h = _size(size)
        if not (isinstance(aa, int) and 1 <= aa <= 8):
            raise ValueError("aa must be 1..8 samples per axis, not %r" % (aa,))
        names = ()
        if aov is not None:
            names = (aov,) if isinstance(aov, str) else tuple(aov)
            bad = [n for n in names if n not in _AOVS]
            if bad or not names:
                raise ValueError("aov names are depth, position and normal, not %r" % (bad or aov,))
        color, depth, position, normal = self._r.render(scene._s, w, h, aa, bool(names))
        if names:
            channels = {"depth": depth, "position": position, "normal": normal}
            return {n: channels[n] for n in names}
        image = color.view(Image)
        image.renderer = self.backend
        image.aa = aa
        return image

    def turntable(self, scene, n, size=(512, 512), aa=1):
        """Yields n frames of the camera turning once about its up vector (as --turntable)."""
        n = int(n)
        if n < 1:
            raise ValueError("a turntable has at least 1 frame, not %d" % n)
        base = scene.copy()
        start = base.camera
        for f in range(n):
            frame = base.copy()
            frame._s.set_camera(_core.turned_camera(start, f / n))
            yield self.render(frame, size=size, aa=aa)

    def animate(self, scene, param, start, stop, n, size=(512, 512), aa=1):
        """Yields n frames with parameter param going from start to stop (as --animate)."""
        n = int(n)
        if n < 1:
            raise ValueError("an animation has at least 1 frame, not %d" % n)
        if param not in scene.params:
            raise ValueError("the scene has no parameter %r (it has: %s)" % (param, ", ".join(scene.params) or "none"))
        for f in range(n):
            frame = scene.copy()
            t = f / (n - 1) if n > 1 else 0.0
            frame.params[param] = start + t * (stop - start)
            yield self.render(frame, size=size, aa=aa)


_default = None


def _default_renderer():
    global _default
    if _default is None:
        _default = Renderer()
    return _default


def write_png(path, image, scene=None):
    """Writes an H x W x 4 uint8 array as a PNG; with scene, its metadata records the scene so
    that ``surfcast render --from PATH`` reproduces the image."""
    pixels = _np.asarray(image)
    if pixels.dtype != _np.uint8 or pixels.ndim != 3 or pixels.shape[2] != 4:
        raise ValueError("write_png takes an H x W x 4 uint8 array, not %s %s" % (pixels.dtype, pixels.shape))
    if scene is not None and not isinstance(scene, Scene):
        raise TypeError("scene must be a surfcast.Scene")
    _core.write_image(_os.fspath(path), _np.ascontiguousarray(pixels), scene._s if scene else None,
                      getattr(image, "aa", 1), getattr(image, "renderer", "gpu"))


def read_metadata(path):
    """The metadata an image records (PNG text, EXR attributes), as a dict."""
    return dict(_core.read_metadata(_os.fspath(path)))
