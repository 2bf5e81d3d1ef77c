"""The one place that configures numba for the dynamics kernels."""

from numba import njit as _njit


def njit(fn):  # noqa: ANN001, ANN201 - decorator passthrough
    """Compile `fn` in nopython mode with an on-disk cache (fast start after the first run)."""
    return _njit(cache=True, fastmath=False, nogil=True)(fn)
