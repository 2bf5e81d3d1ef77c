"""Whether this machine can render (an EGL OpenGL 3.3 context): dataset tests that render need it."""

from __future__ import annotations

import pytest

try:
    import moderngl

    moderngl.create_standalone_context(backend="egl").release()
    HAVE_EGL = True
except Exception:  # pragma: no cover - machines without the EGL/Mesa runtime
    HAVE_EGL = False

needs_egl = pytest.mark.skipif(not HAVE_EGL, reason="no EGL/OpenGL 3.3 context on this machine")
