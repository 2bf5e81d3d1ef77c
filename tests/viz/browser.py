"""A headless Chromium driven over the DevTools protocol, for page tests (Debian's `chromium`)."""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from collections.abc import Callable

import numpy as np

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def screenshot_when(url: str, ready: Callable[[np.ndarray], bool], timeout_s: float = 180.0) -> np.ndarray:
    """Open `url` in headless Chromium and return the first screenshot (H, W, 3) for which `ready`
    holds, polling every 3 s (the last one when `timeout_s` passes)."""
    import websocket
    from PIL import Image

    assert CHROMIUM is not None
    profile = tempfile.mkdtemp(prefix="asvsim-chromium-")
    proc = subprocess.Popen(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--ignore-gpu-blocklist", "--window-size=1280,800", f"--user-data-dir={profile}",
         "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    try:
        port_file = os.path.join(profile, "DevToolsActivePort")
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not (os.path.exists(port_file) and open(port_file).read().strip()):
            time.sleep(0.1)
        port = int(open(port_file).read().split()[0])
        pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json", timeout=10))
        ws = websocket.create_connection([p for p in pages if p["type"] == "page"][0]["webSocketDebuggerUrl"],
                                         timeout=60)  # fmt: skip
        counter = [0]

        def call(method: str, **params: object) -> dict:
            counter[0] += 1
            ws.send(json.dumps({"id": counter[0], "method": method, "params": params}))
            while True:
                msg = json.loads(ws.recv())
                if msg.get("id") == counter[0]:
                    return msg

        call("Page.enable")
        call("Page.navigate", url=url)
        start = time.monotonic()
        shot = np.zeros((1, 1, 3), np.uint8)
        while time.monotonic() - start < timeout_s:
            time.sleep(3.0)
            data = base64.b64decode(call("Page.captureScreenshot", format="png")["result"]["data"])
            shot = np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))
            if ready(shot):
                break
        ws.close()
        return shot
    finally:
        proc.kill()
        proc.wait()
        shutil.rmtree(profile, ignore_errors=True)
