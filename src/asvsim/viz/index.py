"""An `index.html` that shows every picture and plays every video of an output folder.

The page uses relative links only, so it works opened from the file system (no server); each
sub-folder is a section, and JSON summaries are linked.
"""

from __future__ import annotations

import html
import os
from pathlib import Path

PICTURES = (".png", ".jpg", ".jpeg", ".svg")
VIDEOS = (".mp4", ".webm")
LINKED = (".json", ".csv", ".mcap", ".rrd", ".npz")
#: Folders with more pictures than this (datasets) show only their first ones.
MAX_PICTURES_PER_FOLDER = 12


def write_index(out_dir: str | os.PathLike, title: str = "asvsim results") -> Path:
    """Write `out_dir/index.html`; returns its path."""
    out = Path(out_dir)
    groups: dict[str, list[Path]] = {}
    for p in sorted(out.rglob("*")):
        if p.is_file() and p.name != "index.html" and p.suffix.lower() in PICTURES + VIDEOS + LINKED:
            groups.setdefault(p.parent.relative_to(out).as_posix(), []).append(p)
    parts = [
        "<!doctype html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        "<style>body{font-family:sans-serif;margin:1.5em;background:#111418;color:#e6e8ec}"
        "a{color:#7cc4ff}figure{display:inline-block;margin:0.5em;vertical-align:top}"
        "img,video{max-width:640px;border:1px solid #333}figcaption{font-size:0.85em}</style>",
        f"</head><body><h1>{html.escape(title)}</h1>",
    ]
    for folder in sorted(groups, key=lambda f: (f != ".", f)):
        files = groups[folder]
        parts.append(f"<h2>{html.escape('results' if folder == '.' else folder)}</h2>")
        videos = [p for p in files if p.suffix.lower() in VIDEOS]
        pictures = [p for p in files if p.suffix.lower() in PICTURES]
        links = [p for p in files if p.suffix.lower() in LINKED]
        for p in videos:
            rel = html.escape(p.relative_to(out).as_posix())
            parts.append(f'<figure><video src="{rel}" controls muted loop preload="metadata"></video>'
                         f"<figcaption>{rel}</figcaption></figure>")  # fmt: skip
        for p in pictures[:MAX_PICTURES_PER_FOLDER]:
            rel = html.escape(p.relative_to(out).as_posix())
            parts.append(f'<figure><a href="{rel}"><img src="{rel}" loading="lazy" alt="{rel}"></a>'
                         f"<figcaption>{rel}</figcaption></figure>")  # fmt: skip
        if len(pictures) > MAX_PICTURES_PER_FOLDER:
            parts.append(
                f"<p>... and {len(pictures) - MAX_PICTURES_PER_FOLDER} more pictures in {html.escape(folder)}</p>"
            )
        if links:
            items = "".join(
                f'<li><a href="{html.escape(p.relative_to(out).as_posix())}">{html.escape(p.name)}</a></li>'
                for p in links[:50]
            )
            parts.append(f"<ul>{items}</ul>")
    parts.append("</body></html>")
    path = out / "index.html"
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")
    return path
