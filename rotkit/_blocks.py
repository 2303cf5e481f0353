"""Run a row-wise kernel over a large batch in blocks that fit in cache.

A NumPy expression on a million rows allocates a fresh multi-megabyte temporary for every
intermediate; the page faults of those allocations cost more than the arithmetic. Cutting
the batch into blocks of ``BLOCK`` rows keeps the temporaries in cache and roughly halves
the time of the quaternion kernels (measured in benchmarks/bench_kernels.py).
"""

from __future__ import annotations

import numpy as np

BLOCK = 16384


def blockwise(kernel, inputs, out_tail: tuple[int, ...]) -> np.ndarray:
    """``kernel(*rows) -> (n, *out_tail)`` applied to the broadcast leading axes of ``inputs``.

    ``inputs`` is a list of ``(array, tail_ndim)``: the last ``tail_ndim`` axes of each array
    are its per-row shape (e.g. 1 for a quaternion (..., 4), 2 for a matrix (..., 3, 3)); the
    leading axes broadcast together. Returns an array of shape ``lead + out_tail``.
    """
    tails = [a.shape[a.ndim - k :] for a, k in inputs]
    lead = np.broadcast_shapes(*(a.shape[: a.ndim - k] for a, k in inputs))
    rows = [
        np.broadcast_to(a, lead + tail).reshape((-1,) + tail)
        for (a, _), tail in zip(inputs, tails, strict=True)
    ]
    n = rows[0].shape[0]
    if n <= BLOCK:
        return kernel(*rows).reshape(lead + out_tail)
    out = np.empty((n,) + out_tail)
    for start in range(0, n, BLOCK):
        out[start : start + BLOCK] = kernel(*(r[start : start + BLOCK] for r in rows))
    return out.reshape(lead + out_tail)
