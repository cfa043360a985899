"""The analysis's inner loops, compiled by numba (``ROTORBEARING_DISABLE_JIT=1`` runs them as
plain Python, as the core's kernels).

Each reproduces the numpy expression it replaces bit for bit: a sum is numpy's pairwise
summation of a contiguous float64 array (``np.add.reduce``, hence ``np.mean``), in the same
order, so that the figures do not move by a rounding when the loop moves out of numpy.
"""
import numpy as np

from rotorbearing._jit import njit

#: numpy's pairwise summation: below this many values an 8-way unrolled loop, above it halves
_BLOCK = 128


@njit
def _block_sum(a, start, n):
    """numpy's sum of at most _BLOCK values: 8 running sums, combined as a tree, then the rest."""
    if n < 8:
        total = 0.0
        for i in range(start, start + n):
            total += a[i]
        return total
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i, end = start + 8, start + n - n % 8
    while i < end:
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < start + n:
        total += a[i]
        i += 1
    return total


@njit
def pairwise_sum(a, start, n):
    """``np.add.reduce(a[start:start + n])`` for a contiguous float64 ``a``, bit for bit.

    numpy halves a range above _BLOCK values (the first half a multiple of 8) and adds the
    halves' sums; the halving runs here on an explicit stack (numba cannot cache a recursive
    function)."""
    if n <= _BLOCK:
        return _block_sum(a, start, n)
    starts = np.empty(64, np.int64)       # the halving is at most 64 deep
    sizes = np.empty(64, np.int64)
    stages = np.empty(64, np.int64)       # 0: left half to sum, 1: right half to sum, 2: both summed
    lefts = np.empty(64)
    top, value = 0, 0.0
    starts[0], sizes[0], stages[0] = start, n, 0
    while top >= 0:
        s, m = starts[top], sizes[top]
        half = m // 2
        half -= half % 8
        if m <= _BLOCK:
            value = _block_sum(a, s, m)
            top -= 1
        elif stages[top] == 0:
            stages[top] = 1
            top += 1
            starts[top], sizes[top], stages[top] = s, half, 0
        elif stages[top] == 1:
            lefts[top], stages[top] = value, 2
            top += 1
            starts[top], sizes[top], stages[top] = s + half, m - half, 0
        else:
            value = lefts[top] + value
            top -= 1
    return value


@njit
def mean_square_displacements(p, q, n_cut, out):
    """``out[r, k - 1] = np.mean((p[r, k:] - p[r, :-k]) ** 2 + (q[r, k:] - q[r, :-k]) ** 2)`` for
    every row r and k = 1 .. n_cut: the 0-1 test's M_c(n), the O(N n_cut) part of its cost."""
    size = p.shape[1]
    terms = p[0].copy()            # a contiguous buffer for the pairwise sum
    for r in range(p.shape[0]):
        for k in range(1, n_cut + 1):
            m = size - k
            for i in range(m):
                dp = p[r, i + k] - p[r, i]
                dq = q[r, i + k] - q[r, i]
                terms[i] = dp * dp + dq * dq
            out[r, k - 1] = pairwise_sum(terms, 0, m) / m


@njit
def section_labels(points, tol, max_centres, labels):
    """Label each point (rows) with the first earlier centre it lies within ``tol`` of in every
    column, or make it a new centre; returns the number of centres, or -1 once a point would be
    centre number ``max_centres + 1`` (the labels then stop there).  A NaN is near nothing."""
    centres = np.empty(max_centres + 1, np.int64)     # the centres' rows in ``points``
    count = 0
    for r in range(points.shape[0]):
        label = -1
        for i in range(count):
            near = True
            for j in range(points.shape[1]):
                if not abs(points[r, j] - points[centres[i], j]) <= tol:
                    near = False
                    break
            if near:
                label = i
                break
        if label < 0:
            if count > max_centres - 1:
                return -1
            centres[count] = r
            label = count
            count += 1
        labels[r] = label
    return count
