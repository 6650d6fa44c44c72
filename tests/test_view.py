"""`balance view SPEC|DIR -o X.html` (issue 10, item 3), through the real command line:
one self-contained page that renders offline in headless Chromium (two mechanisms, the
original's shaking-force arrow far longer than the balanced one's), no external fetch,
deterministic bytes, the compiled directory never written, a user's file never replaced,
bad input located with exit 2.

The screenshot test needs Chromium (Debian package `chromium`; .ci/run installs it): it
is skipped when no Chromium is found, except on CI (CI set), where that is a failure."""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.clirun import balance

REPO = Path(__file__).resolve().parents[1]
RRR = REPO / "specs" / "fourbar_rrr.yaml"
GENERATED = REPO / "generated"
TIMEOUT = 300
WINDOW = (1280, 720)


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    env["MPLBACKEND"] = "Agg"
    return env


def _view(*args: object, cwd: Path) -> subprocess.CompletedProcess[str]:
    """`balance view ARGS` in `cwd`, in this process (typer's CliRunner)."""
    return balance("view", *args, cwd=cwd)


def _tree_digest(directory: Path) -> dict[str, str]:
    return {
        str(p.relative_to(directory)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(directory.rglob("*"))
        if p.is_file()
    }


@pytest.fixture(scope="module")
def rrr_page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("view")
    r = _view(RRR, "-o", tmp / "rrr.html", cwd=tmp)
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stdout and "original" in r.stdout and "balanced" in r.stdout
    assert sorted(p.name for p in tmp.iterdir()) == ["rrr.html"]  # one file, nothing else
    return tmp / "rrr.html"


def test_page_is_self_contained(rrr_page: Path) -> None:
    text = rrr_page.read_text(encoding="utf-8")
    # no element loads anything: every script is inline, no stylesheet, image or frame
    assert not re.search(r"<(script|link|img|iframe|embed|object)\b[^>]*\b(src|href)\s*=", text)
    # the scene's commands are data: URLs; nothing is fetched from a network address
    assert not re.search(r"""fetch\(\s*["'](?!data:)""", text)
    assert 'fetch("data:application/octet-binary;base64,' in text
    assert '<meta name="generator" content="balance-compiler view">' in text
    for label in ("original", "balanced", "peak shaking force", "centre of mass"):
        assert label in text


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


# Chromium's own background services (time, accounts, checkin, spelling dictionaries):
# requests the browser makes whatever the page, so they are not the page's
BROWSER_HOSTS = ("google.com", "gvt1.com", "googleapis.com")


def _page_requests(net_log: Path) -> set[str]:
    """The http(s) URLs Chromium's net log records, minus the browser's own services."""
    import json
    from urllib.parse import urlsplit

    doc = json.loads(net_log.read_text(encoding="utf-8"))
    urls = set()
    for event in doc.get("events", []):
        params = event.get("params") or {}
        for key in ("url", "original_url"):
            url = params.get(key)
            if isinstance(url, str) and url.startswith(("http://", "https://")):
                urls.add(url)
    host = lambda u: urlsplit(u).hostname or ""  # noqa: E731
    return {
        u for u in urls if not any(host(u) == h or host(u).endswith("." + h) for h in BROWSER_HOSTS)
    }


def _screenshot(page: Path, out: Path, budget_ms: int) -> Path:
    exe = _chromium()
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("Chromium is not installed on CI (.ci/run installs the chromium package)")
        pytest.skip("Chromium is not installed (Debian package chromium)")
    png = out / f"shot_{budget_ms}.png"
    argv = [
        exe,
        "--headless",
        "--no-sandbox",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        # offline: every network request goes to a closed port and no name resolves
        "--proxy-server=127.0.0.1:9",
        "--host-resolver-rules=MAP * ~NOTFOUND",
        f"--user-data-dir={out / 'profile'}",
        f"--window-size={WINDOW[0]},{WINDOW[1]}",
        f"--virtual-time-budget={budget_ms}",
        f"--log-net-log={out / f'net_{budget_ms}.json'}",
        f"--screenshot={png}",
        page.resolve().as_uri(),
    ]
    subprocess.run(argv, capture_output=True, timeout=TIMEOUT, check=False)
    assert png.is_file(), "Chromium wrote no screenshot"
    return png


def test_page_renders_offline_in_chromium(rrr_page: Path, tmp_path: Path) -> None:
    """The scene draws both mechanisms, and the original's shaking-force arrow (red) is
    far larger than the balanced one's (only the red dot of its frame point), at two
    instants of the animation."""
    import matplotlib.image as mpimg

    for budget in (700, 2300):
        img = mpimg.imread(_screenshot(rrr_page, tmp_path, budget))[..., :3]
        assert img.shape[:2] == (WINDOW[1], WINDOW[0])
        assert float(img.std()) > 0.05  # not blank
        scene = img[60:500]  # above the legend, below the top bar
        ink = scene.min(axis=2) < 0.6
        red = (scene[..., 0] > 0.7) & (scene[..., 1] < 0.3) & (scene[..., 2] < 0.3)
        half = WINDOW[0] // 2
        left_ink, right_ink = int(ink[:, :half].sum()), int(ink[:, half:].sum())
        left_red, right_red = int(red[:, :half].sum()), int(red[:, half:].sum())
        assert left_ink > 1500 and right_ink > 1500, (left_ink, right_ink)
        assert left_red > 300 and left_red > 2.5 * right_red, (left_red, right_red)
        # the page asked for nothing on the network (only the browser's own services did)
        assert _page_requests(tmp_path / f"net_{budget}.json") == set()


def test_directory_read_only_deterministic_and_own_file_only(tmp_path: Path) -> None:
    src = GENERATED / "fourbar_rrr"
    before = _tree_digest(src)
    a, b = tmp_path / "a.html", tmp_path / "b.html"
    r = _view(src, "-o", a, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = _view(src, "-o", b, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert a.read_bytes() == b.read_bytes()  # same directory -> same bytes
    assert _tree_digest(src) == before  # nothing written into the compiled directory
    r = _view(src, "-o", a, cwd=tmp_path)  # its own page: replaced
    assert r.returncode == 0, r.stderr
    # a user's file is refused, untouched
    user = tmp_path / "notes.html"
    user.write_text("<html>mine</html>", encoding="utf-8")
    r = _view(src, "-o", user, cwd=tmp_path)
    assert r.returncode == 2
    assert "not written by balance view" in r.stderr and "Traceback" not in r.stderr
    assert user.read_text(encoding="utf-8") == "<html>mine</html>"
    # a directory at -o, and -o inside the viewed directory
    (tmp_path / "d").mkdir()
    assert _view(src, "-o", tmp_path / "d", cwd=tmp_path).returncode == 2
    r = _view(src, "-o", src / "view.html", cwd=tmp_path)
    assert r.returncode == 2 and "never writes into" in r.stderr
    assert _tree_digest(src) == before


def test_bad_inputs_are_located(tmp_path: Path) -> None:
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "design.json").write_text("{}", encoding="utf-8")
    r = _view(bad, "-o", tmp_path / "x.html", cwd=tmp_path)
    assert r.returncode == 2 and "design.json:1:1:" in r.stderr, r.stderr
    spec = tmp_path / "broken.yaml"
    spec.write_text(RRR.read_text(encoding="utf-8").replace("name: fourbar_rrr", "name: [x"))
    r = _view(spec, "-o", tmp_path / "y.html", cwd=tmp_path)
    assert r.returncode == 2 and "broken.yaml:" in r.stderr and "Traceback" not in r.stderr
    r = _view(tmp_path / "missing.yaml", cwd=tmp_path)
    assert r.returncode == 2 and "missing.yaml" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad", "broken.yaml"]


def test_robot_directory_shows_every_stage(tmp_path: Path) -> None:
    """A robot (a mechanism spec, strategy momentum): its two stages animated."""
    r = _view(GENERATED / "rpr3_idler", "-o", tmp_path / "robot.html", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "2 stages" in r.stdout
    text = (tmp_path / "robot.html").read_text(encoding="utf-8")
    for stage in ("original", "balanced"):
        assert f"<b>{stage}</b>" in text


def test_motion_force_is_mass_times_centre_of_mass_acceleration() -> None:
    """Two independent computations agree: the shaking force the page draws (autodiff of
    Drake's momentum along the closed motion) and -m a_com from the centre-of-mass
    positions it marks, by periodic central differences over one turn: their gap is the
    differences' O(h^2) error (about 1 % at 120 frames, a quarter of it at 240); the
    balanced stage's force, moment and centre-of-mass travel vanish."""
    import numpy as np

    from compiler.view.motion import load_motion

    errors = []
    for frames in (120, 240):
        motion = load_motion(GENERATED / "fourbar_rrr", frames)
        assert [s.stage for s in motion.stages] == ["original", "balanced"]
        orig, bal = motion.stages
        dt = float(motion.t[1] - motion.t[0])
        assert np.allclose(np.diff(motion.t), dt)
        com = orig.com
        acc = (np.roll(com, -1, axis=0) - 2 * com + np.roll(com, 1, axis=0)) / dt**2
        errors.append(
            np.max(np.linalg.norm(orig.force + orig.mass * acc, axis=1)) / orig.peak_force
        )
        assert orig.peak_force > 1e3  # 6.16e3 N
        assert bal.peak_force / orig.peak_force < 1e-9
        assert bal.peak_moment / orig.peak_moment < 1e-9
        assert bal.com_travel < 1e-9 * orig.com_travel + 1e-12
    assert errors[0] < 0.02 and errors[1] < errors[0] / 3.5, errors  # second order in h


def test_page_path_rule(tmp_path: Path) -> None:
    """Only a new path or a page of balance view may be written; a symbolic link (even to
    a page of ours), a directory, a user's file are refused."""
    from compiler.output import OutputError
    from compiler.view.page import GENERATOR, check_page_path

    check_page_path(tmp_path / "new.html")
    ours = tmp_path / "ours.html"
    ours.write_text(f"<!DOCTYPE html>\n<html>\n<head>\n  {GENERATOR}\n", encoding="utf-8")
    check_page_path(ours)
    link = tmp_path / "link.html"
    link.symlink_to(ours)
    for bad in (link, tmp_path, tmp_path / "ours.html" / "x.html"):
        with pytest.raises(OutputError):
            check_page_path(bad)
    late = tmp_path / "late.html"  # the mark must be in the head, not anywhere
    late.write_text("x" * 5000 + GENERATOR, encoding="utf-8")
    with pytest.raises(OutputError):
        check_page_path(late)
