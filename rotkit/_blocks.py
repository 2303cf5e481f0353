"""Run a row-wise kernel over a large batch in blocks that fit in cache.

A NumPy expression on a million rows allocates a fresh multi-megabyte temporary for every
intermediate; the page faults of those allocations cost more than the arithmetic. Cutting
the batch into blocks of ``BLOCK`` rows keeps the temporaries in cache and roughly halves
the time of the quaternion kernels (measured in benchmarks/bench_kernels.py). The kernel
writes its rows into the block of the one output array, so no result is copied twice.
"""

from __future__ import annotations

import numpy as np

#: Rows per block: a column of a block is 64 KiB, so the dozen temporaries of a kernel stay
#: in the 512 KiB L2 cache of a core (16384 rows ran slower on the benchmark machine).
BLOCK = 8192


def blockwise(kernel, inputs, out_tail: tuple[int, ...]) -> np.ndarray:
    """``kernel(*rows, out)`` applied to the broadcast leading axes of ``inputs``.

    ``inputs`` is a list of ``(array, tail_ndim)``: the last ``tail_ndim`` axes of each array
    are its per-row shape (e.g. 1 for a quaternion (..., 4), 2 for a matrix (..., 3, 3)); the
    leading axes broadcast together. The kernel receives blocks of rows ``(m, *tail)`` and
    fills ``out`` ``(m, *out_tail)``. Returns an array of shape ``lead + out_tail``.
    """
    tails = [a.shape[a.ndim - k :] for a, k in inputs]
    lead = np.broadcast_shapes(*(a.shape[: a.ndim - k] for a, k in inputs))
    rows = [
        np.broadcast_to(a, lead + tail).reshape((-1,) + tail)
        for (a, _), tail in zip(inputs, tails, strict=True)
    ]
    n = rows[0].shape[0]
    out = np.empty((n,) + out_tail)
    for start in range(0, n, BLOCK):
        block = slice(start, start + BLOCK)
        kernel(*(r[block] for r in rows), out=out[block])
    return out.reshape(lead + out_tail)


def columns(rows: np.ndarray) -> np.ndarray:
    """A block of rows ``(m, *tail)`` as contiguous columns ``(*tail, m)``.

    One transposing copy, after which every component (``(r11, r12, r13), … = columns(R)``)
    is a contiguous array, which the element-wise arithmetic that follows reads at full speed.
    """
    m = len(rows)
    return np.ascontiguousarray(rows.reshape(m, -1).T).reshape(rows.shape[1:] + (m,))
