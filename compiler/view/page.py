"""The page `balance view` writes: Meshcat's static HTML with a label over every stage,
a legend with the measured peaks, and a generator mark; and the rule for its path.

The labels are meshcat's own text objects (a canvas texture on a plane in the
mechanism's plane, added by one inline script through the viewer's command handler),
so they move with the camera. Everything from the design record (names) is escaped for
the place it goes: HTML text, or a JSON string inside a script.

The output path: a new file, or a file this command wrote before (it carries
`GENERATOR` in its head); anything else (a user's file, a directory, a symbolic link, a
device) is refused with an `OutputError` (exit 2) before any work is done.
"""

from __future__ import annotations

import html
import json
import os
import stat
from pathlib import Path

from compiler.output import OutputError
from compiler.view.motion import ViewMotion
from compiler.view.scene import CYCLE, Layout

GENERATOR = '<meta name="generator" content="balance-compiler view">'
_HEAD_BYTES = 4096


def check_page_path(path: Path | str) -> None:
    """Raise `OutputError` unless `path` may be (re)written by `balance view`."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    except NotADirectoryError:
        raise OutputError(path, "cannot be created: a parent is not a directory") from None
    except OSError as e:
        raise OutputError(path, f"cannot be examined: {e.strerror}") from None
    if stat.S_ISLNK(st.st_mode):
        raise OutputError(path, "is a symbolic link: refusing to replace it")
    if not stat.S_ISREG(st.st_mode):
        raise OutputError(path, "exists and is not a regular file: refusing to replace it")
    try:
        with open(path, "rb") as f:
            head = f.read(_HEAD_BYTES)
    except OSError as e:
        raise OutputError(path, f"cannot be read: {e.strerror}") from None
    if GENERATOR.encode() not in head:
        raise OutputError(
            path,
            "exists and was not written by balance view: refusing to replace it; choose another -o",
        )


def _js(value: object) -> str:
    """A JSON literal safe inside a <script> element."""
    return (
        json.dumps(value, ensure_ascii=True)
        .replace("<", "\\u003c")
        .replace(">", "\\u003e")
        .replace("&", "\\u0026")
    )


def _labels_script(motion: ViewMotion, lay: Layout) -> str:
    """Meshcat text planes: the stage's name over each stage."""
    w = 0.4 * lay.spacing
    commands = []
    for i, st in enumerate(motion.stages):
        x = lay.offsets[i] + lay.x_mid
        y = lay.top + 0.3 * w
        tag = f"balance-label-{i}"
        commands.append(
            {
                "type": "set_object",
                "path": f"/labels/{st.stage}",
                "object": {
                    "metadata": {"version": 4.5, "type": "Object"},
                    "geometries": [
                        {
                            "uuid": f"{tag}-geometry",
                            "type": "PlaneGeometry",
                            "width": w,
                            "height": w,
                            "widthSegments": 1,
                            "heightSegments": 1,
                        }
                    ],
                    "textures": [
                        {
                            "uuid": f"{tag}-texture",
                            "type": "_text",
                            "text": st.stage,
                            "font_size": 36,
                            "font_face": "sans-serif",
                        }
                    ],
                    "materials": [
                        {
                            "uuid": f"{tag}-material",
                            "type": "MeshBasicMaterial",
                            "map": f"{tag}-texture",
                            "transparent": True,
                            "depthTest": False,  # drawn over the mechanism
                        }
                    ],
                    "object": {
                        "uuid": f"{tag}-object",
                        "type": "Mesh",
                        "geometry": f"{tag}-geometry",
                        "material": f"{tag}-material",
                        "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, 0.05 * w, 1],
                    },
                },
            }
        )
    body = "\n".join(f"  viewer.handle_command({_js(c)});" for c in commands)
    return f'<script id="balance-labels">\n{body}\n</script>\n'


def _number(x: float, unit: str) -> str:
    return f"{x:.3g} {unit}"


def _legend(motion: ViewMotion, lay: Layout) -> str:
    e = html.escape
    rows = []
    for st in motion.stages:
        rows.append(
            "<tr>"
            f"<td><b>{e(st.stage)}</b></td>"
            f"<td>{e(_number(st.peak_force, 'N'))}</td>"
            f"<td>{e(_number(st.peak_moment, 'N m'))}</td>"
            f"<td>{e(_number(st.com_travel, 'm'))}</td>"
            f"<td>{e(_number(st.mass, 'kg'))}</td>"
            "</tr>"
        )
    cycle = CYCLE
    note = ""
    if motion.kind == "arm":
        note = (
            "<div>A serial arm's design claims decoupled dynamics (a constant, diagonal "
            "mass matrix), not a balanced frame: its shaking force and moment are shown "
            "for comparison, not as a claim.</div>\n"
        )
    fscale = f"{1.0 / lay.force_scale:.3g} N" if lay.force_scale else "-"
    mscale = f"{1.0 / lay.moment_scale:.3g} N m" if lay.moment_scale else "-"
    return (
        '<div id="balance-legend" style="position:fixed;left:8px;bottom:8px;max-width:52em;'
        "padding:6px 10px;background:rgba(255,255,255,0.88);border:1px solid #bbb;"
        'font:13px sans-serif;color:#111;z-index:10">\n'
        f"<div><b>{e(motion.name)}</b>: the design stages left to right, one cycle in "
        f"{cycle:.3g} s of playback ({e(motion.motion)})</div>\n"
        '<table style="border-collapse:collapse;margin:4px 0" cellpadding="2">'
        "<tr><th></th><th>peak shaking force</th><th>peak shaking moment</th>"
        "<th>centre of mass travel</th><th>mass</th></tr>\n" + "\n".join(rows) + "\n</table>\n"
        '<div><span style="color:#d91a1a">&#9632;</span> red arrow: the shaking force, the '
        "force the mechanism applies to its frame, drawn at the world origin (red dot), "
        f"1 m of arrow = {e(fscale)}. "
        '<span style="color:#7333bf">&#9632;</span> violet (counter-clockwise) or '
        '<span style="color:#f28c1a">&#9632;</span> orange (clockwise) disc: the shaking '
        f"moment about that point, 1 m of radius = {e(mscale)}. "
        '<span style="color:#0d59d9">&#9632;</span> blue ball and line: the centre of mass '
        "of the whole mechanism and its path. Force and moment: minus the time derivative of "
        "Drake's momentum along the motion closed from each SDFormat file.</div>\n"
        + note
        + "</div>\n"
    )


def page(scene_html: str, motion: ViewMotion, lay: Layout) -> str:
    """Meshcat's page with the title, generator mark, labels and legend."""
    title = html.escape(f"{motion.name}: balance view")
    head = f"<head>\n  {GENERATOR}"
    if "<head>" not in scene_html or "</body>" not in scene_html:
        raise RuntimeError("unexpected Meshcat page (no <head> or </body>)")
    out = scene_html.replace("<head>", head, 1)
    out = out.replace("<title>Drake MeshCat</title>", f"<title>{title}</title>", 1)
    i = out.rfind("</body>")
    return out[:i] + _labels_script(motion, lay) + _legend(motion, lay) + out[i:]
