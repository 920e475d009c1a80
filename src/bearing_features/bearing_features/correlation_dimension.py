# Copyright 2026 Bearing monitoring team
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Correlation dimension (CD), thesis §4.1.2 and §5.2.8, Eqs. (4.3), (5.13), (5.14).

The pair-distance step is the cost: 4000 vectors of length 15 give 8 million pairs.
It is done by compiled (numba) passes over the pairs without storing them (see
:func:`correlation_sum`), so memory is O(M + bins) and no n x n matrix is built;
the rows of the pair triangle are shared between threads (the kernel releases the GIL).
The distances are summed in SIMD lanes over the pairs, with the float operations of the
plain loop over the vector's components (:func:`_pair_pass`). For the slope alone only
the pairs below a cut-off past the scaling region are histogrammed
(:func:`_cut_slope`); the fit is the one of the full pass, which runs instead whenever
that could not be so.
"""

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
import math
import os

import numba
from numba.extending import intrinsic
import numpy as np

from .embedding import delay_embed

# Reassociation lets the 15-term sum vectorize; no 'nnan'/'ninf' (min starts at +inf).
_FASTMATH = {'reassoc', 'contract', 'arcp', 'nsz'}


@numba.njit(cache=True, nogil=True, fastmath=_FASTMATH)
def _pair_range(v, theiler):
    n, m = v.shape
    dmin = np.inf
    dmax = 0.0
    for i in range(n):
        vi = v[i]
        for j in range(i + 1 + theiler, n):
            vj = v[j]
            s = v.dtype.type(0.0)
            for k in range(m):
                d = vi[k] - vj[k]
                s += d * d
            dmax = max(dmax, s)
            if s > 0.0:
                dmin = min(dmin, s)
    return np.sqrt(dmin), np.sqrt(dmax)


@numba.njit(cache=True, nogil=True, fastmath=_FASTMATH)
def _pair_histogram(v, theiler, lo, step, log_scale, nbins):
    """
    Histogram of pair distances: bin b holds pairs with r_b <= d < r_{b+1}.

    ``log_scale``: bins equal in log(d) (lo = log(dmin)), else in d.
    Pairs below the first edge go to bin 0, above the last to bin nbins-1.
    """
    n, m = v.shape
    hist = np.zeros(nbins, dtype=np.int64)
    for i in range(n):
        vi = v[i]
        for j in range(i + 1 + theiler, n):
            vj = v[j]
            s = v.dtype.type(0.0)
            for k in range(m):
                d = vi[k] - vj[k]
                s += d * d
            if log_scale:
                if s <= 0.0:
                    b = 0
                else:
                    b = int((0.5 * np.log(s) - lo) / step)
            else:
                b = int((np.sqrt(s) - lo) / step)
            if b < 0:
                b = 0
            elif b >= nbins:
                b = nbins - 1
            hist[b] += 1
    return hist


@numba.njit(cache=True, nogil=True)
def _max_distance_bound(v, order, r):
    """
    Longest pair distance, pruned by the triangle inequality ``d_ij <= r_i + r_j``.

    ``r`` are the distances to the centroid and ``order`` sorts them descending; only
    pairs that could beat the current best are computed (a few hundred of 8 million).
    """
    n, m = v.shape
    best = 0.0
    for a in range(n):
        i = order[a]
        if 2.0 * r[i] <= best:
            break
        for b in range(a + 1, n):
            j = order[b]
            if r[i] + r[j] <= best:
                break
            s = 0.0
            for k in range(m):
                d = v[i, k] - v[j, k]
                s += d * d
            s = math.sqrt(s)
            if s > best:
                best = s
    return best


@intrinsic
def _fma(typingctx, a, b, c):
    """Return ``a * b + c`` rounded once (``llvm.fma``; a libm call where the CPU has no FMA)."""
    def codegen(context, builder, signature, args):
        return builder.fma(*args)
    return a(a, b, c), codegen


# Columns j per block of the pair pass: the block's sums and the m rows of vt stay in L1.
_BLOCK = 256
_INT32_MAX = 0x7fffffff
_INF_BITS = 0x7f800000          # +inf as float32 bits: no cut


@numba.njit(cache=True, nogil=True)
def _pair_pass(vt, theiler, inv_width, cut2, nbins, first_row=0, row_step=1):
    """
    One pass: the exact extremes and the fine histogram (from 0) of the pairs below a cut.

    ``vt`` holds the vectors as columns (shape (m, n), float32): the squared distances
    from vector i to a block of j > i are formed in SIMD lanes of consecutive j, each
    with the float operations, in the order, of the scalar loop over k
    ``s = 0; s += d_k*d_k`` (fast-math) as LLVM compiled it on an AVX-512 machine for
    m < 64 (the test's plain loop; the pass used it until the lanes ran over j): eight
    partial sums ``p_l`` over k = l, l+8, .. below the last multiple of 8 (fused
    multiply-add), reduced as ((p0+p4) + (p2+p6)) + ((p1+p5) + (p3+p7)), then the
    remaining k added in order by fused multiply-add (for m < 8 only the last step).
    No fast-math flag is set here, so the compiler keeps this order on any machine and
    every pair's sum, bin and extreme is the same whichever way the j loop is vectorised.

    Pairs with a squared distance ``s >= cut2`` are not histogrammed (so every pair
    left out has a bin at least that of ``cut2``); the extremes (the shortest nonzero
    distance and the longest) are taken over every pair. Bins at or past
    ``nbins`` go to the last bin. Only the rows ``first_row, first_row + row_step, ...``
    (pairs i < j) are counted, so ``row_step`` calls with ``first_row = 0 .. row_step-1``
    split the pairs into nearly equal shares of the triangle.
    """
    m, n = vt.shape
    nv = (m // 8) * 8
    hist = np.zeros(nbins, dtype=np.int64)
    lanes = np.empty((8, _BLOCK), dtype=vt.dtype)
    s = np.empty(_BLOCK, dtype=vt.dtype)
    # For floats >= 0 the order of the int32 bit patterns is the float order, and
    # integer min/max reduce in SIMD lanes (a float max would need fast-math).
    si = s.view(np.int32)
    cut_bits = np.array([cut2], dtype=np.float32).view(np.int32)[0]
    near = np.empty(_BLOCK, dtype=np.int32)
    bins = np.empty(_BLOCK, dtype=np.int64)
    dmin_bits = np.int32(_INT32_MAX)
    dmax_bits = np.int32(0)
    for i in range(first_row, n, row_step):
        for jb in range(i + 1 + theiler, n, _BLOCK):
            nb = min(_BLOCK, n - jb)
            if nv == 8:
                # 8 <= m < 16 (the thesis m = 15): the eight products summed at once,
                # without the round trips through the lanes.
                x0, x1, x2, x3 = vt[0, i], vt[1, i], vt[2, i], vt[3, i]
                x4, x5, x6, x7 = vt[4, i], vt[5, i], vt[6, i], vt[7, i]
                r0, r1 = vt[0, jb:jb + nb], vt[1, jb:jb + nb]
                r2, r3 = vt[2, jb:jb + nb], vt[3, jb:jb + nb]
                r4, r5 = vt[4, jb:jb + nb], vt[5, jb:jb + nb]
                r6, r7 = vt[6, jb:jb + nb], vt[7, jb:jb + nb]
                for j in range(nb):
                    d0 = x0 - r0[j]
                    d1 = x1 - r1[j]
                    d2 = x2 - r2[j]
                    d3 = x3 - r3[j]
                    d4 = x4 - r4[j]
                    d5 = x5 - r5[j]
                    d6 = x6 - r6[j]
                    d7 = x7 - r7[j]
                    s[j] = (((d0 * d0 + d4 * d4) + (d2 * d2 + d6 * d6))
                            + ((d1 * d1 + d5 * d5) + (d3 * d3 + d7 * d7)))
            elif nv > 0:
                for k in range(8):
                    x = vt[k, i]
                    row = vt[k, jb:jb + nb]
                    lane = lanes[k]
                    for j in range(nb):
                        d = x - row[j]
                        lane[j] = d * d
                for k in range(8, nv):
                    x = vt[k, i]
                    row = vt[k, jb:jb + nb]
                    lane = lanes[k % 8]
                    for j in range(nb):
                        d = x - row[j]
                        lane[j] = _fma(d, d, lane[j])
                p0, p1, p2, p3 = lanes[0], lanes[1], lanes[2], lanes[3]
                p4, p5, p6, p7 = lanes[4], lanes[5], lanes[6], lanes[7]
                for j in range(nb):
                    s[j] = (((p0[j] + p4[j]) + (p2[j] + p6[j]))
                            + ((p1[j] + p5[j]) + (p3[j] + p7[j])))
            else:
                for j in range(nb):
                    s[j] = 0.0
            for k in range(nv, m):
                x = vt[k, i]
                row = vt[k, jb:jb + nb]
                for j in range(nb):
                    d = x - row[j]
                    s[j] = _fma(d, d, s[j])
            bmax = np.int32(0)
            bmin = np.int32(_INT32_MAX)
            bpos = np.int32(_INT32_MAX)
            for j in range(nb):
                t = si[j]
                bmax = max(bmax, t)
                bmin = min(bmin, t)
                bpos = min(bpos, t if t > 0 else np.int32(_INT32_MAX))
            dmax_bits = max(dmax_bits, bmax)
            dmin_bits = min(dmin_bits, bpos)
            if bmin >= cut_bits:
                continue
            if cut_bits == _INF_BITS:
                # No cut: the bins in SIMD lanes, then the increments.
                for j in range(nb):
                    bins[j] = min(int(math.sqrt(s[j]) * inv_width), nbins - 1)
                for j in range(nb):
                    hist[bins[j]] += 1
            else:
                # The near pairs (a few per cent, in runs) gathered without a branch.
                cnt = 0
                for j in range(nb):
                    near[cnt] = j
                    cnt += si[j] < cut_bits
                for q in range(cnt):
                    hist[min(int(math.sqrt(s[near[q]]) * inv_width), nbins - 1)] += 1
    if dmin_bits == _INT32_MAX:
        dmin = np.inf
    else:
        dmin = np.float64(np.array([dmin_bits], dtype=np.int32).view(np.float32)[0])
    dmax = np.float64(np.array([dmax_bits], dtype=np.int32).view(np.float32)[0])
    return hist, math.sqrt(dmin), math.sqrt(dmax)


@numba.njit(cache=True, nogil=True)
def _fine_bin(s, inv_width):
    """Fine bin of a squared distance ``s``, by the arithmetic of :func:`_pair_pass`."""
    return int(math.sqrt(s) * inv_width)


_FINE_BINS = 1 << 16
# The cut is placed where a random sample of pairs puts C at _CUT_MARGIN times the top
# of the scaling region: a sample C of 4e-2 from 5000 pairs is 200 pairs (7 % Poisson
# error), so the exact C at the cut falls below 1e-2 only if the sample misses by a
# factor of four; then, or when the fit needs a radius past the cut, the full pass runs.
_CUT_MARGIN = 4.0
_CUT_SAMPLE = 5000
_MIN_POINTS = 4          # radii of the smallest scaling region (fit_scaling_region)


def default_workers():
    """Threads for the pair pass: the cores this process may run on."""
    return len(os.sched_getaffinity(0))


def _resolve_workers(workers, n):
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f'workers must be at least 1, got {workers}')
    return min(workers, n)


def _centred_float32(vectors, theiler):
    # float32 halves the memory traffic and doubles the SIMD width of the distance
    # loop; the relative distance error (~1e-7) is far below the radius step.
    v = np.asarray(vectors, dtype=float)
    v = np.ascontiguousarray((v - v.mean(axis=0)).astype(np.float32))
    if v.shape[0] - int(theiler) < 2:
        raise ValueError('too few vectors for a correlation sum')
    return v


def _fine_width(v):
    """Fine-bin width: 2^-16 of a bound on the longest distance (pruned search, under 1 ms)."""
    r = np.sqrt(np.sum(v.astype(np.float64) ** 2, axis=1))
    bound = _max_distance_bound(v, np.argsort(-r), r) * (1.0 + 1e-6) + 1e-300
    return bound / _FINE_BINS


def _fine_pass(v, theiler, inv_width, cut2, nbins, workers):
    """
    :func:`_pair_pass` over all rows, in ``workers`` threads (the kernel drops the GIL).

    Every pair is computed by the same instructions whichever thread takes it, so the
    result does not depend on ``workers``.
    """
    vt = np.ascontiguousarray(v.T)
    cut2 = np.float32(cut2)
    if workers == 1:
        return _pair_pass(vt, theiler, inv_width, cut2, nbins)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        parts = list(pool.map(
            lambda r: _pair_pass(vt, theiler, inv_width, cut2, nbins, r, workers),
            range(workers)))
    hist = np.sum([p[0] for p in parts], axis=0)
    return hist, min(p[1] for p in parts), max(p[2] for p in parts)


def _n_pairs(n, theiler):
    """Pairs i < j with j - i > theiler."""
    k = n - theiler
    return k * (k - 1) // 2


def _radius_grid(dmin, dmax, n_radii, spacing):
    if not np.isfinite(dmin) or dmax <= dmin:
        raise ValueError('degenerate point set (all distances equal or zero)')
    k = np.arange(1, n_radii + 1)
    if spacing == 'linear':
        step = (dmax - dmin) / n_radii
        return dmin + k * step, step
    if spacing == 'log':
        lo = np.log(dmin)
        step = (np.log(dmax) - lo) / n_radii
        return np.exp(lo + k * step), step
    raise ValueError(f'unknown spacing {spacing!r}')


def _fine_counts(fine, width, radii, n_pairs):
    """
    Pairs closer than each radius, read from the fine histogram (``fine``, from bin 0).

    Interpolated linearly inside the fine bin a radius falls in; NaN where that bin
    is at or past the end of ``fine`` when ``fine`` is shorter than the full grid
    (a histogram cut short: only its complete bins are read).
    """
    cum = np.concatenate(([0], np.cumsum(fine)))
    q = radii / width
    b = np.minimum(np.floor(q).astype(np.int64), _FINE_BINS - 1)
    if fine.size < _FINE_BINS:
        known = b < fine.size - 1
        bk = np.where(known, b, 0)
        counts = np.where(known, cum[bk] + (q - bk) * fine[bk], np.nan)
    else:
        counts = cum[b] + (q - b) * fine[b]
    counts[-1] = n_pairs                   # C(d_max) = 1, as in the exact method
    return counts


def _fine_sum(v, width, n_radii, spacing, theiler, workers):
    """Return :func:`correlation_sum` (method 'fine') of prepared vectors and bin width."""
    fine, dmin, dmax = _fine_pass(v, theiler, 1.0 / width, np.inf, _FINE_BINS,
                                  _resolve_workers(workers, v.shape[0]))
    radii, _ = _radius_grid(dmin, dmax, n_radii, spacing)
    n_pairs = int(fine.sum())
    return radii, _fine_counts(fine, width, radii, n_pairs) / float(n_pairs), n_pairs


@dataclass(frozen=True)
class CorrelationSum:
    """Correlation sum C(eps) on the radius grid (Eq. 4.3) and the fitted slope."""

    radii: np.ndarray
    c: np.ndarray
    fit_mask: np.ndarray
    dimension: float
    n_vectors: int
    n_pairs: int


def correlation_sum(vectors, n_radii=100, spacing='linear', theiler=0, method='fine',
                    workers=None):
    """
    Correlation sum of Eq. (4.3) at ``n_radii`` radii between the shortest and longest distance.

    Parameters
    ----------
    vectors : ndarray, shape (M, m)
        Reconstructed vectors (Eq. 5.13).
    n_radii : int
        Number of radii; the thesis divides the range between the shortest and the
        longest distance by 100 (§5.2.8).
    spacing : {'linear', 'log'}
        'linear' is the thesis grid ``eps_k = d_min + k (d_max - d_min)/n_radii``,
        k = 1..n_radii; 'log' spaces the radii evenly in log(eps) over the same range.
    theiler : int
        Pairs with |i - j| <= theiler are left out (0: only i = j; the thesis uses none).
    method : {'fine', 'exact'}
        'exact': two passes over the pairs, the first for the shortest and longest
        distance, the second counting on the radius grid. 'fine' (default, about a
        sixth of the cost): the longest distance is bounded first by a pruned search (the
        triangle inequality, under 1 ms), then one pass histograms the distances on
        2^16 bins from 0 to that bound while tracking the exact extremes; the counts at
        the radii are read from the cumulative fine histogram, interpolated linearly
        inside the one fine bin a radius falls in (the counting error is at most the
        content of that bin, 1/65536 of the distance range).
    workers : int, optional
        Threads sharing the pair pass of 'fine' (default: :func:`default_workers`);
        the result is the same for any number.

    Returns
    -------
    radii, c : ndarray, shape (n_radii,)
        ``c[k]`` is the fraction of pairs (i < j) closer than ``radii[k]`` (Heaviside
        with H(0) = 0). Self-pairs are excluded, as in Grassberger & Procaccia (1983).
    n_pairs : int

    """
    theiler = int(theiler)
    v = _centred_float32(vectors, theiler)
    if method == 'fine':
        return _fine_sum(v, _fine_width(v), n_radii, spacing, theiler, workers)
    if method != 'exact':
        raise ValueError(f'unknown method {method!r}')
    dmin, dmax = (float(d) for d in _pair_range(v, theiler))
    radii, step = _radius_grid(dmin, dmax, n_radii, spacing)
    if spacing == 'linear':
        hist = _pair_histogram(v, theiler, dmin, step, False, n_radii)
    else:
        hist = _pair_histogram(v, theiler, np.log(dmin), step, True, n_radii)
    n_pairs = int(hist.sum())
    # cumsum(hist)[k] counts the pairs with d < radii[k] (the pair at d_max is put
    # into the last bin, so C(d_max) = 1; that point is never in a scaling region).
    return radii, np.cumsum(hist) / float(n_pairs), n_pairs


def _sample_sq(v, theiler, n_sample=_CUT_SAMPLE):
    """
    Sorted squared distances of ``n_sample`` random pairs (fixed seed).

    They only place the cut of :func:`_cut_slope`: its cost depends on them, its
    result does not.
    """
    n = v.shape[0]
    rng = np.random.default_rng(0)
    i, j = rng.integers(0, n, (2, n_sample))
    keep = np.abs(i - j) > theiler
    d = v[i[keep]] - v[j[keep]]
    return np.sort(np.einsum('ij,ij->i', d, d))


def _cut_slope(v, width, n_radii, spacing, c_range, theiler, workers, min_points):
    """
    Return the slope of :func:`fit_scaling_region` from a pass histogramming the near pairs only.

    ``v`` are the centred float32 vectors and ``width`` the fine-bin width of
    :func:`correlation_sum` (method 'fine').

    Pairs farther than a cut-off (placed from a random sample of pairs so that about
    ``_CUT_MARGIN * c_range[1]`` of them are nearer) need no histogram write; the fine
    bins below the cut are complete and the number of pairs is known in closed form,
    so C is exact on every radius below the cut. When at least ``min_points`` of those
    radii lie in ``c_range`` and C at the cut is above it, the scaling region, and so
    the fit, is that of the full pass. Returns None otherwise, or when the sample
    already shows that the region is too small (the fit then takes the radii nearest
    the range, which may lie anywhere): the full pass is needed.
    """
    lo, hi = c_range
    n = v.shape[0]
    inv_width = 1.0 / width
    sample = _sample_sq(v, theiler)
    positive = sample[sample > 0]
    if positive.size < 2:
        return None
    est_radii, _ = _radius_grid(math.sqrt(positive[0]), width * _FINE_BINS, n_radii, spacing)
    est_c = np.searchsorted(sample, est_radii ** 2) / sample.size
    if np.count_nonzero((est_c >= lo) & (est_c <= hi)) < min_points:
        return None
    cut2 = np.float32(sample[min(int(_CUT_MARGIN * hi * sample.size), sample.size - 1)])
    b_cut = _fine_bin(cut2, inv_width)
    if b_cut >= _FINE_BINS - 1:
        return None
    # bins 0 .. b_cut-1 are complete: every pair left out has a bin >= b_cut.
    fine, dmin, dmax = _fine_pass(v, theiler, inv_width, cut2, b_cut + 1,
                                  _resolve_workers(workers, n))
    if not np.isfinite(dmin) or dmax <= dmin:
        return None
    n_pairs = _n_pairs(n, theiler)
    radii, _ = _radius_grid(dmin, dmax, n_radii, spacing)
    c = _fine_counts(fine, width, radii, n_pairs) / float(n_pairs)
    # Every radius past the cut has C >= c_cut (> hi: outside the region).
    c_cut = fine[:-1].sum() / float(n_pairs)
    known = np.isfinite(c)
    if not (c_cut > hi and np.count_nonzero(known & (c >= lo) & (c <= hi)) >= min_points):
        return None
    return fit_scaling_region(radii, c, c_range=c_range, min_points=min_points)[0]


def fit_scaling_region(radii, c, c_range=(1e-4, 1e-2), min_points=_MIN_POINTS):
    """
    Least-squares slope of log C versus log eps over the scaling region.

    The scaling region is the set of radii whose correlation sum lies in ``c_range``:
    above the lower bound the count statistics are good (at 8 million pairs,
    C = 1e-4 is 800 pairs, a 3.5 % Poisson error), below the upper bound (1 % of
    the pairs) the radius is small compared with the attractor, so the curve has
    not yet bent over towards saturation (the slope of the Lorenz attractor falls
    from 2.05 to 1.6 between C = 1e-2 and C = 0.2). The thesis does not state its
    region ("the slope ... by using the least square method", §5.2.8). If fewer
    than ``min_points`` radii fall inside, the ``min_points`` radii whose log C is
    nearest the centre of the range (in log) are used.

    Returns
    -------
    slope : float
    mask : ndarray of bool

    """
    radii = np.asarray(radii, dtype=float)
    c = np.asarray(c, dtype=float)
    ok = c > 0
    mask = ok & (c >= c_range[0]) & (c <= c_range[1])
    if mask.sum() < min_points:
        centre = 0.5 * (np.log(c_range[0]) + np.log(c_range[1]))
        dist = np.where(ok, np.abs(np.log(np.where(ok, c, 1.0)) - centre), np.inf)
        order = np.argsort(dist)[:min_points]
        mask = np.zeros_like(ok)
        mask[order[np.isfinite(dist[order])]] = True
    if mask.sum() < 2:
        return float('nan'), mask
    lx = np.log(radii[mask])
    ly = np.log(c[mask])
    slope = np.polyfit(lx, ly, 1)[0]
    return float(slope), mask


def correlation_dimension_vectors(vectors, n_radii=100, spacing='linear', c_range=(1e-4, 1e-2),
                                  theiler=0, full_output=False, method='fine', workers=None,
                                  cut=True):
    """
    Correlation dimension of a set of reconstructed vectors.

    The slope of log C(eps) against log eps, Eq. (4.3).

    See :func:`correlation_sum` and :func:`fit_scaling_region` for the parameters.
    With ``full_output`` a :class:`CorrelationSum` is returned instead of the slope.
    ``cut`` (method 'fine', slope only): histogram only the pairs nearer than a cut-off
    past the scaling region (:func:`_cut_slope`; about 12 % less CPU on a thesis window,
    a random sample of 5000 pairs more where it is not used); the slope is that of the
    full pass (``cut=False``), which runs instead whenever the fit could need a radius
    past the cut (e.g. the band-passed windows of :func:`bandpass_cd`).
    """
    if method == 'fine' and not full_output:
        theiler = int(theiler)
        v = _centred_float32(vectors, theiler)
        width = _fine_width(v)
        slope = (_cut_slope(v, width, n_radii, spacing, c_range, theiler, workers, _MIN_POINTS)
                 if cut else None)
        if slope is None:
            radii, c, _ = _fine_sum(v, width, n_radii, spacing, theiler, workers)
            slope = fit_scaling_region(radii, c, c_range=c_range, min_points=_MIN_POINTS)[0]
        return slope
    radii, c, n_pairs = correlation_sum(vectors, n_radii=n_radii, spacing=spacing, theiler=theiler,
                                        method=method, workers=workers)
    slope, mask = fit_scaling_region(radii, c, c_range=c_range, min_points=_MIN_POINTS)
    if full_output:
        return CorrelationSum(radii, c, mask, slope, int(np.asarray(vectors).shape[0]),
                              int(n_pairs))
    return slope


def correlation_dimension(x, m=15, tau=8, alpha=15, n_radii=100, spacing='linear',
                          c_range=(1e-4, 1e-2), theiler=0, full_output=False, method='fine',
                          workers=None, cut=True):
    """
    Correlation dimension (CD) of a time series, thesis §5.2.8.

    Vectors by Eq. (5.13) with vector length ``m = 15``, delay ``tau = 8`` and spacing
    ``alpha = 15`` (thesis values, §4.1.2); their number M by Eq. (5.14); all pair
    distances; ``n_radii = 100`` radii between the shortest and the longest distance;
    slope of log C(eps) (Eq. 4.3) against log eps by least squares over the scaling
    region of :func:`fit_scaling_region`.

    Parameters
    ----------
    x : array_like, shape (N,)
        Time series (raw acceleration at 6 kHz in the thesis).
    m, tau, alpha : int
        Vector length, delay and spacing of the vectors (:func:`delay_embed`).
    n_radii, spacing, theiler, method, workers
        As in :func:`correlation_sum`.
    cut : bool
        As in :func:`correlation_dimension_vectors` (the slope is the same either way).
    c_range : (float, float)
        Correlation-sum range of the scaling region (:func:`fit_scaling_region`).
    full_output : bool
        Return the :class:`CorrelationSum` instead of the slope alone.

    Returns
    -------
    float
        The correlation dimension (NaN if the signal is degenerate, e.g. constant).

    """
    v = delay_embed(x, m=m, tau=tau, alpha=alpha)
    try:
        return correlation_dimension_vectors(v, n_radii=n_radii, spacing=spacing,
                                             c_range=c_range, theiler=theiler,
                                             full_output=full_output, method=method,
                                             workers=workers, cut=cut)
    except ValueError:
        if full_output:
            raise
        return float('nan')
