// Surfcast's page: the controls are HTML beside the picture's canvas; the module (surfcast.js,
// src/web/web_module.cpp) renders with WebGL2 on a hidden canvas and hands back RGBA8 bytes,
// which go onto #picture. As in the desktop viewer: reduced resolution while the view moves,
// full resolution once it rests; a formula with an error keeps the last good surface.
"use strict";

const FULL = 512;    // pixels a side at rest
const MOVING = 128;  // while dragging, zooming or typing
const REST_MS = 180; // the view rests this long after the last move

const page = {
  module: null,
  size: FULL,     // the next scheduled frame's
  restTimer: 0,
  pending: false, // a frame is scheduled
  threads: 1,     // the module's (sc_start)
  resting: true,  // no frame is due: the full one after the last move is drawn
  sceneName: "",
  lastFrame: null,
};

function callJson(name, types, args) {
  const text = page.module.ccall(name, "string", types, args);
  return JSON.parse(text);
}

function status(text, inexact) {
  const el = document.getElementById("status");
  el.textContent = text;
  el.classList.toggle("inexact", !!inexact);
}

// Renders at `size` a side into #picture (its pixel size; CSS shows it at 512 px).
function render(size) {
  const frame = callJson("sc_render", ["number", "number"], [size, size]);
  if (!frame.ok) {
    status("render failed: " + frame.error, true);
    return frame;
  }
  const canvas = document.getElementById("picture");
  if (canvas.width !== size) canvas.width = canvas.height = size;
  const pointer = page.module.ccall("sc_pixels", "number", [], []);
  const bytes = new Uint8ClampedArray(page.module.HEAPU8.buffer, pointer, size * size * 4);
  const image = new ImageData(new Uint8ClampedArray(bytes), size, size);
  canvas.getContext("2d").putImageData(image, 0, 0);
  page.lastFrame = frame;
  const share = frame.rays ? (100 * frame.repaired / frame.rays).toFixed(3) : "0";
  if (frame.exact)
    status(`exact: ${frame.rays} rays, ${share}% redone on the CPU (${page.threads} thread${page.threads > 1 ? "s" : ""}), ` +
      `${frame.ms.toFixed(0)} ms (${size}²)`, false);
  else
    status(`NOT exact: ${frame.undecided} of ${frame.rays} rays undecided (drawn as the best guess)`, true);
  return frame;
}

// A low-resolution frame now, the full one when the view has rested.
function moved() {
  page.resting = false;
  page.size = MOVING;
  schedule();
  clearTimeout(page.restTimer);
  page.restTimer = setTimeout(() => {
    page.size = FULL;
    schedule();
  }, REST_MS);
}

function schedule() {
  if (page.pending) return;
  page.pending = true;
  requestAnimationFrame(() => {
    page.pending = false;
    const size = page.size;
    render(size);
    if (size === FULL && !page.pending) page.resting = true; // the full frame after the last move
  });
}

// The id suffix of surface i's controls: "" for the first (#formula, #formula-error), "-i" after.
const suffix = (i) => (i === 0 ? "" : "-" + i);

function showScene(scene) {
  page.sceneName = scene.name;
  showSurfaces(scene.surfaces);
  showParameters(scene.parameters);
  for (const b of document.querySelectorAll("#gallery button"))
    b.setAttribute("aria-pressed", b.dataset.name === scene.name ? "true" : "false");
}

// One fieldset a surface: its formula (its error under it), front and back colours, opacity.
function showSurfaces(surfaces) {
  const box = document.getElementById("surfaces");
  box.textContent = "";
  surfaces.forEach((surface, i) => {
    const set = document.createElement("fieldset");
    set.className = "surface";
    const legend = document.createElement("legend");
    legend.textContent = surfaces.length > 1 ? `surface ${i + 1}: f(x, y, z) = 0` : "f(x, y, z) = 0";
    const field = document.createElement("textarea");
    field.id = "formula" + suffix(i);
    field.rows = 3;
    field.spellcheck = false;
    field.value = surface.formula;
    field.setAttribute("aria-label", legend.textContent);
    const error = document.createElement("p");
    error.id = "formula-error" + suffix(i);
    error.className = "formula-error";
    error.setAttribute("role", "alert");
    let typing = 0;
    field.addEventListener("input", () => {
      clearTimeout(typing);
      typing = setTimeout(() => setFormula(field.value.trim(), i), 250);
    });
    const look = document.createElement("div");
    look.className = "look";
    const front = colourInput("front", surface.front, i), back = colourInput("back", surface.back, i);
    const opacity = document.createElement("input");
    opacity.type = "range";
    opacity.min = 0;
    opacity.max = 1;
    opacity.step = 0.01;
    opacity.value = surface.opacity;
    opacity.id = "opacity" + suffix(i);
    opacity.setAttribute("aria-label", "opacity");
    const lookChanged = () => {
      const r = setLook(i, front.input.value, back.input.value, Number(opacity.value));
      if (r.ok) moved(); else status(r.error, true);
    };
    for (const el of [front.input, back.input, opacity]) el.addEventListener("input", lookChanged);
    const opacityLabel = document.createElement("label");
    opacityLabel.append("opacity ", opacity);
    look.append(front.label, back.label, opacityLabel);
    set.append(legend, field, error, look);
    if (surfaces.length > 1) {
      const remove = document.createElement("button");
      remove.type = "button";
      remove.textContent = "Remove";
      remove.addEventListener("click", () => afterChange(callJson("sc_remove_surface", ["number"], [i])));
      set.append(remove);
    }
    box.append(set);
  });
}

function colourInput(side, value, i) {
  const input = document.createElement("input");
  input.type = "color";
  input.value = value;
  input.id = side + suffix(i);
  const label = document.createElement("label");
  label.append(side + " ", input);
  return { input, label };
}

function showParameters(parameters) {
  const box = document.getElementById("parameters");
  box.textContent = "";
  for (const p of parameters) {
    const row = document.createElement("div");
    row.className = "parameter";
    const label = document.createElement("label");
    label.textContent = p.name;
    const slider = document.createElement("input");
    slider.type = "range";
    slider.min = p.min;
    slider.max = p.max;
    slider.step = (p.max - p.min) / 1000 || 0.001;
    slider.value = p.value;
    const value = document.createElement("output");
    value.textContent = Number(p.value).toPrecision(4);
    slider.addEventListener("input", () => {
      const r = callJson("sc_set_parameter", ["string", "number"], [p.name, Number(slider.value)]);
      if (r.ok) {
        value.textContent = Number(slider.value).toPrecision(4);
        moved();
      } else status(r.error, true);
    });
    label.htmlFor = slider.id = "param-" + p.name;
    row.append(label, slider, value);
    box.append(row);
  }
}

// Drag: a turn of the view by pixels of a view `height` tall.
function rotate(dx, dy, height = document.getElementById("picture").height) {
  page.module.ccall("sc_rotate", null, ["number", "number", "number"], [dx, dy, height]);
}

// Surface i's colours ("#rrggbb") and opacity.
function setLook(i, front, back, opacity) {
  return callJson("sc_set_look", ["number", "string", "string", "number"], [i, front, back, opacity]);
}

function addSurface(formula) {
  return afterChange(callJson("sc_add_surface", ["string"], [formula]));
}

// A scene change that redraws the controls (a surface added or removed).
function afterChange(r) {
  if (r.ok) {
    showScene(r);
    moved();
  } else status(r.error, true);
  return r;
}

// The error under surface i's formula, with a caret at its column; null clears it.
function showFormulaError(answer, i = 0) {
  const field = document.getElementById("formula" + suffix(i));
  const el = document.getElementById("formula-error" + suffix(i));
  if (!answer) {
    el.textContent = "";
    field.classList.remove("bad");
    field.removeAttribute("aria-invalid");
    return;
  }
  field.classList.add("bad");
  field.setAttribute("aria-invalid", "true");
  let text = answer.error;
  if (answer.column) text += "\n" + field.value.split("\n")[0] + "\n" + " ".repeat(answer.column - 1) + "^".repeat(answer.length || 1);
  el.textContent = text;
}

// Surface i's formula from the field (the test gives it directly: the field shows it too).
function setFormula(text, i = 0) {
  const field = document.getElementById("formula" + suffix(i));
  if (field.value.trim() !== text) field.value = text;
  const r = callJson("sc_set_formula", ["number", "string"], [i, text]);
  if (!r.ok) {
    showFormulaError(r, i); // the last good surface stays on screen
    return r;
  }
  showFormulaError(null, i);
  showParameters(r.parameters); // its identifiers are its sliders now (the field keeps its text)
  moved();
  return r;
}

function openGallery(name, size = FULL) {
  const r = callJson("sc_open_gallery", ["string"], [name]);
  if (r.ok) {
    showScene(r);
    render(size);
  } else status(r.error, true);
  return r;
}

function openSceneText(text, fileName, size = FULL) {
  const r = callJson("sc_open_scene", ["string", "string"], [text, fileName]);
  if (r.ok) {
    showScene(r);
    render(size);
  } else status(r.error.startsWith(fileName) ? r.error : fileName + ": " + r.error, true); // FILE:LINE: what
  return r;
}

// The scene as shown, as a scene file (TOML).
function sceneToml() {
  return callJson("sc_scene_toml", [], []).toml;
}

// base64url of UTF-8 text, and back: the share link's #scene=.
function binaryString(bytes) { // what btoa takes: a character a byte
  let s = "";
  for (const b of bytes) s += String.fromCharCode(b);
  return s;
}
function toBase64Url(text) {
  return btoa(binaryString(new TextEncoder().encode(text))).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}
function fromBase64Url(text) {
  const s = atob(text.replace(/-/g, "+").replace(/_/g, "/"));
  return new TextDecoder().decode(Uint8Array.from(s, (c) => c.charCodeAt(0)));
}

function shareLink() {
  return location.origin + location.pathname + "#scene=" + toBase64Url(sceneToml());
}

// PNG chunks: CRC-32 (ISO 3309) as PNG defines it.
const crcTable = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();
function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = crcTable[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
// An iTXt chunk (UTF-8, uncompressed): keyword, 0, flag 0, method 0, no language, no
// translated keyword, the text.
function itxtChunk(key, text) {
  const enc = new TextEncoder();
  const data = [...enc.encode(key), 0, 0, 0, 0, 0, ...enc.encode(text)];
  const type = enc.encode("iTXt");
  const chunk = new Uint8Array(12 + data.length);
  const view = new DataView(chunk.buffer);
  view.setUint32(0, data.length);
  chunk.set(type, 4);
  chunk.set(data, 8);
  view.setUint32(8 + data.length, crc32(chunk.subarray(4, 8 + data.length)));
  return chunk;
}
// The canvas's PNG with the scene in its metadata (surfcast:scene, as `surfcast render` writes
// it), inserted after IHDR, so that `surfcast render --from FILE` reproduces the view.
async function pngWithScene() {
  const canvas = document.getElementById("picture");
  const blob = await new Promise((resolve) => canvas.toBlob(resolve, "image/png"));
  const png = new Uint8Array(await blob.arrayBuffer());
  const ihdrEnd = 8 + 12 + new DataView(png.buffer).getUint32(8);
  const size = canvas.width + "x" + canvas.height;
  const chunks = [itxtChunk("surfcast:scene", sceneToml()), itxtChunk("surfcast:size", size)];
  const total = png.length + chunks.reduce((n, c) => n + c.length, 0);
  const out = new Uint8Array(total);
  out.set(png.subarray(0, ihdrEnd), 0);
  let at = ihdrEnd;
  for (const c of chunks) {
    out.set(c, at);
    at += c.length;
  }
  out.set(png.subarray(ihdrEnd), at);
  return out;
}

function wireControls() {
  const canvas = document.getElementById("picture");
  const pointers = new Map();
  let pinch = 0;
  canvas.addEventListener("pointerdown", (e) => {
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    try {
      canvas.setPointerCapture(e.pointerId); // the drag goes on outside the canvas
    } catch (_) {
      // a pointer the browser no longer tracks (or a synthetic one): the drag works without
    }
  });
  const forget = (e) => {
    pointers.delete(e.pointerId);
    pinch = 0;
  };
  canvas.addEventListener("pointerup", forget);
  canvas.addEventListener("pointercancel", forget);
  canvas.addEventListener("pointermove", (e) => {
    const last = pointers.get(e.pointerId);
    if (!last) return;
    const rect = canvas.getBoundingClientRect();
    if (pointers.size === 1) {
      rotate(e.clientX - last.x, e.clientY - last.y, rect.height);
      moved();
    }
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (pointers.size === 2) { // pinch: the distance's ratio, in wheel steps of 10%
      const [a, b] = [...pointers.values()];
      const d = Math.hypot(a.x - b.x, a.y - b.y);
      if (pinch > 0 && d > 0) {
        const cx = ((a.x + b.x) / 2 - rect.left) / rect.width, cy = ((a.y + b.y) / 2 - rect.top) / rect.height;
        page.module.ccall("sc_zoom", null, ["number", "number", "number"], [Math.log(d / pinch) / Math.log(1 / 0.9), cx, cy]);
        moved();
      }
      pinch = d;
    }
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const rect = canvas.getBoundingClientRect();
    const steps = -Math.sign(e.deltaY) * Math.min(3, Math.abs(e.deltaY) / 100 || 1);
    page.module.ccall("sc_zoom", null, ["number", "number", "number"],
      [steps, (e.clientX - rect.left) / rect.width, (e.clientY - rect.top) / rect.height]);
    moved();
  }, { passive: false });
  canvas.addEventListener("dragover", (e) => e.preventDefault());
  canvas.addEventListener("drop", async (e) => {
    e.preventDefault();
    const file = e.dataTransfer.files[0];
    if (file) openSceneText(await file.text(), file.name);
  });

  document.getElementById("add-surface").addEventListener("click", () =>
    addSurface("x^2 + y^2 + z^2 - 1"));
  document.getElementById("reset").addEventListener("click", () => {
    page.module.ccall("sc_reset_view", null, [], []);
    render(FULL);
  });
  document.getElementById("share").addEventListener("click", () => {
    const field = document.getElementById("share-link");
    field.value = shareLink();
    field.select();
    history.replaceState(null, "", field.value);
  });
  document.getElementById("save").addEventListener("click", async () => {
    const bytes = await pngWithScene();
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob([bytes], { type: "image/png" }));
    a.download = (page.sceneName || "surface") + ".png";
    a.click();
  });
}

// The module the server allows: on threads where the page is cross-origin isolated (its
// server sends Cross-Origin-Opener-Policy: same-origin and Cross-Origin-Embedder-Policy:
// require-corp, so that SharedArrayBuffer exists), else on one.
function loadModule() {
  const threads = self.crossOriginIsolated === true && typeof SharedArrayBuffer !== "undefined";
  const script = document.createElement("script");
  script.src = threads ? "surfcast-threads.js" : "surfcast.js";
  return new Promise((resolve, reject) => {
    script.onload = () => resolve(createSurfcast());
    script.onerror = () => reject(new Error("cannot load " + script.src));
    document.head.append(script);
  });
}

async function main() {
  page.module = await loadModule();
  const started = callJson("sc_start", ["string"], ["#surfcast-gl"]);
  if (!started.ok) {
    status(started.error, true);
    return;
  }
  page.renderer = started.renderer;
  page.threads = started.threads;
  // The gallery with the viewer's thumbnails (screenshots/gallery, copied beside the page).
  const gallery = document.getElementById("gallery");
  for (const s of callJson("sc_gallery", [], [])) {
    const button = document.createElement("button");
    button.type = "button";
    button.dataset.name = s.name;
    button.setAttribute("role", "listitem");
    const img = document.createElement("img");
    img.src = "thumbnails/" + s.name + ".png";
    img.alt = "";
    img.loading = "lazy";
    button.append(img, s.title || s.name);
    button.addEventListener("click", () => openGallery(s.name));
    gallery.append(button);
  }
  wireControls();
  const hash = new URLSearchParams(location.hash.slice(1));
  if (hash.has("scene")) openSceneText(fromBase64Url(hash.get("scene")), "share link");
  else openGallery("barth-sextic");
  window.surfcastFirstPictureMs = performance.now(); // from the page's start (the load figure)
  window.surfcastReady = true;
}

// What the browser test (tests/web/page_test.py) drives.
// The picture's pixels, RGBA, rows from the top.
function pixels() {
  const c = document.getElementById("picture");
  return Array.from(c.getContext("2d").getImageData(0, 0, c.width, c.height).data);
}
async function savedPngBase64() {
  return btoa(binaryString(await pngWithScene()));
}
window.surfcastPage = { render, setFormula, openGallery, openSceneText, sceneToml, shareLink, pixels, rotate,
  savedPngBase64, addSurface, setLook, renderer: () => page.renderer, threads: () => page.threads,
  resting: () => page.resting };

main();
