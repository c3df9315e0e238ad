// Certified float over several surfaces (BANDED_LAYERS: composite.frag, nearest.frag): each
// surface's T by column and band of rows from the CPU in double, restricted to the band in v
// and in w to the band's window and its halves (GpuRenderer::uploadCompositeBands,
// core/column_bands.h; root.frag's start without deep bands). Surface s's T from texel
// s uBandTexels, its windows from s uWindowTexels (its scales: the caller's offset).
#if BANDED_LAYERS
uniform FLOAT_BUFFER uBandN;
uniform FLOAT_BUFFER uBandWindow;
uniform int uBandRows;
uniform int uBandTexels;
uniform int uWindowTexels;

// Window i (0: the band window whole, 1: its left half, 2: its right half) of pixel column p,
// band of row q.
int bandColumn(int p, int q, int i) { return ((q / uBandRows) * BAND_WINDOWS + i) * uImageSize.x + p; }

// Surface s's first crossing in [from, hi] (-1: none), and where its next search starts: on the
// whole window first, and where that is not certain, on the left half's part of [from, hi],
// then, where it holds no crossing for certain, the right half's; each on w' = (w - w0) / (w1 -
// w0) of its window (a window too narrow to halve is window 1 whole, and window 2 empty).
// HALVES_FIRST (from degree 13, as root.frag): the halves alone. c and cv: the ray's
// coefficients on the window that holds the crossing (`here`, its (w0, w1)), for its
// derivatives. An uncertain search of a half returns -1 with certain false: the pixel goes to
// the CPU whole.
float halvesCrossing(TEXEL_BUFFER t, FLOAT_BUFFER bound, int s, int scaleOffset, int p, int q, vec2 unit, float from,
                     float hi, float tolerance, float delta, int steps, inout bool certain, out float next,
                     out REAL c[MAX_COEFFS], out REAL cv[MAX_COEFFS], out vec2 here) {
  next = hi;
  here = vec2(0.0, 1.0);
  for (int i = HALVES_FIRST; i <= 2; ++i) {
    int column = bandColumn(p, q, i);
    vec2 window = FETCH(uBandWindow, s * uWindowTexels + column).xy;
    float lo = max(from, window.x), top = min(hi, window.y);
    if (!(window.x < window.y && lo < top)) continue;
    float span = window.y - window.x;
    BOUND(e);
    contractCertified(t, bound, uBandN, s * uBandTexels, scaleOffset, column, q, unit, c, cv, e);
    bool sure;
    REAL nextLocal;
    REAL w = certifiedFirstRootNext(c, REAL((lo - window.x) / span), REAL((top - window.x) / span), e,
                                    REAL(tolerance / span), REAL(delta / span), steps, sure, nextLocal);
    if (i == 0 && !sure) continue; // the whole could not decide: its halves do
    certain = certain && sure;
    if (!sure) return -1.0;
    if (i == 0 && w < REAL(0.0)) return -1.0; // none in [from, hi], for certain
    if (w >= REAL(0.0)) {
      here = window;
      float hit = window.x + float(w) * span;
      next = max(window.x + float(nextLocal) * span, hit + tolerance);
      return hit;
    }
  }
  return -1.0;
}
#endif
