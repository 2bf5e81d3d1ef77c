"""Whether this machine can render (an EGL OpenGL 3.3 context): dataset tests that render need it."""

from __future__ import annotations

import pytest

from asvsim.sensors.camera.render import egl_available

HAVE_EGL = egl_available()

needs_egl = pytest.mark.skipif(not HAVE_EGL, reason="no EGL/OpenGL 3.3 context on this machine")
