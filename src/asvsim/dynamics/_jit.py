"""The one place that configures numba for the dynamics kernels.

Note for developers: numba's on-disk cache is invalidated by the timestamp of the file that defines
the compiled function only. The helpers here are inlined into `integrators.integrate_batch`, so after
editing a helper module delete the caches (`find src -name "*.nb[ic]" -delete`).
"""

from numba import njit as _njit


def njit(fn):  # noqa: ANN001, ANN201 - decorator passthrough
    """Compile `fn` in nopython mode with an on-disk cache (fast start after the first run)."""
    return _njit(cache=True, nogil=True, error_model="numpy")(fn)


def njit_inline(fn):  # noqa: ANN001, ANN201
    """Like `njit`, and inlined into its callers at the numba IR level (small hot helpers)."""
    return _njit(cache=True, nogil=True, error_model="numpy", inline="always")(fn)
