"""The compile cache: a hit gives the bytes a compile gives, without importing sympy;
anything stale, corrupt or disabled is compiled afresh; concurrent compiles are safe.
Fresh interpreters where the process is the subject (what a hit imports, concurrent
processes); the other compiles in this process."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from compiler import cache
from tests.clirun import balance
from tests.test_cli import REPO, _env

SPEC = REPO / "specs" / "fourbar_rrr.yaml"


def _compile(
    out: Path, cache_dir: Path, *args: str, **env: str
) -> subprocess.CompletedProcess[str]:
    """`balance compile SPEC -o OUT` with the cache in `cache_dir`, in this process (typer's
    CliRunner; the cache is read and written as from a process of its own)."""
    return balance("compile", SPEC, "-o", out, *args, BALANCE_CACHE_DIR=str(cache_dir), **env)


def _files(d: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(d.iterdir()) if p.is_file()}


def _entries(cache_dir: Path) -> list[Path]:
    return sorted(cache_dir.glob("*.json")) if cache_dir.exists() else []


def test_a_hit_gives_the_compiled_bytes_without_sympy(tmp_path: Path) -> None:
    c = tmp_path / "cache"
    fresh = _compile(tmp_path / "a", c, BALANCE_CACHE="off")
    assert fresh.returncode == 0, fresh.stderr
    assert _entries(c) == []  # disabled: nothing stored
    first = _compile(tmp_path / "b", c)
    assert first.returncode == 0, first.stderr
    (entry,) = _entries(c)
    probe = (
        "import sys\n"
        "from compiler.cli import main\n"
        f"sys.argv = ['balance', 'compile', {str(SPEC)!r}, '-o', {str(tmp_path / 'c')!r}]\n"
        "try:\n    main()\nexcept SystemExit as e:\n    assert not e.code, e.code\n"
        "print(sorted(m for m in ('sympy', 'numpy', 'pydantic', 'jinja2') if m in sys.modules))\n"
    )
    hit = subprocess.run(
        [sys.executable, "-c", probe],
        cwd=REPO,
        env=_env(BALANCE_CACHE_DIR=str(c)),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert hit.returncode == 0, hit.stderr
    assert "sympy" not in hit.stdout and "numpy" not in hit.stdout, hit.stdout
    files = _files(tmp_path / "a")
    assert files and _files(tmp_path / "b") == files == _files(tmp_path / "c")
    assert _entries(c) == [entry]


@pytest.mark.parametrize(
    "damage",
    ["truncate", "garbage", "digest", "other-key"],
)
def test_a_damaged_entry_is_compiled_afresh_and_replaced(tmp_path: Path, damage: str) -> None:
    c = tmp_path / "cache"
    assert _compile(tmp_path / "a", c).returncode == 0
    (entry,) = _entries(c)
    text = entry.read_text(encoding="utf-8")
    doc = json.loads(text)
    if damage == "truncate":
        entry.write_text(text[: len(text) // 2], encoding="utf-8")
    elif damage == "garbage":
        entry.write_bytes(b"\xff\x00not json")
    elif damage == "digest":  # an artifact changed on disk: its digest no longer matches
        doc["files"]["balanced.sdf"] = doc["files"]["balanced.sdf"].replace("0.", "9.", 1)
        entry.write_text(json.dumps(doc), encoding="utf-8")
    else:  # a valid entry of another key under this name
        doc["key"] = "0" * 64
        entry.write_text(json.dumps(doc), encoding="utf-8")
    proc = _compile(tmp_path / "b", c)
    assert proc.returncode == 0, proc.stderr
    assert _files(tmp_path / "b") == _files(tmp_path / "a")
    assert json.loads(entry.read_text(encoding="utf-8")) == json.loads(text)  # rewritten


def test_no_cache_flag_neither_reads_nor_writes(tmp_path: Path) -> None:
    c = tmp_path / "cache"
    assert _compile(tmp_path / "a", c, "--no-cache").returncode == 0
    assert _entries(c) == []


def test_an_unusable_cache_directory_does_not_fail_the_compile(tmp_path: Path) -> None:
    blocker = tmp_path / "not-a-dir"
    blocker.write_text("a file where the cache directory would go", encoding="utf-8")
    proc = _compile(tmp_path / "a", blocker / "cache")
    assert proc.returncode == 0, proc.stderr
    assert {"original.sdf", "balanced.sdf", "plant.py", "derivation.tex", "design.json"} <= set(
        _files(tmp_path / "a")
    )


def test_concurrent_compiles_share_one_valid_entry(tmp_path: Path) -> None:
    c = tmp_path / "cache"
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "compiler.cli",
                "compile",
                str(SPEC),
                "-o",
                str(tmp_path / f"o{i}"),
            ],
            cwd=REPO,
            env=_env(BALANCE_CACHE_DIR=str(c)),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        for i in range(3)
    ]
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    outs = [_files(tmp_path / f"o{i}") for i in range(3)]
    assert outs[0] and outs[0] == outs[1] == outs[2]
    (entry,) = _entries(c)
    assert not [p for p in c.iterdir() if p.name.endswith(".tmp")]
    doc = json.loads(entry.read_text(encoding="utf-8"))
    assert {k: v.encode() for k, v in doc["files"].items()} == {
        k: v for k, v in outs[0].items() if k in doc["files"]
    }


def test_the_key_follows_spec_bytes_path_and_compiler(monkeypatch: pytest.MonkeyPatch) -> None:
    base = cache.key("specs/x.yaml", b"a: 1\n")
    assert cache.key("specs/x.yaml", b"a: 2\n") != base
    assert cache.key("./specs/x.yaml", b"a: 1\n") != base
    monkeypatch.setattr(cache, "fingerprint", lambda: "another compiler")
    assert cache.key("specs/x.yaml", b"a: 1\n") != base


def test_the_default_directory_is_outside_the_repository(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("BALANCE_CACHE_DIR", raising=False)
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    d = cache.directory().resolve()
    assert d.name == "balance-compiler" and REPO.resolve() not in d.parents
    monkeypatch.setenv("XDG_CACHE_HOME", "/var/tmp/xdg")
    assert cache.directory() == Path("/var/tmp/xdg/balance-compiler")
