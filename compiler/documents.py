"""The registry of document formats: which spec a YAML file is, which compiled design a
directory holds, and the load, compile, render, describe and verify functions of each.

Two formats share the command line (`balance check|compile|verify`):

- `mechanism`: every linkage, robot and serial arm (docs/spec.md; compiler.spec.loader,
  compiler.pipeline, compiler.emit, compiler.verify.report);
- `block`: the Scott-Russell building block, until the mechanism format can pass a
  slider-crank's change points (compiler.spec.block, compiler.block.block_compile,
  compiler.emit.block_design, compiler.verify.block).

A spec is recognised by its top-level key (`mechanism:`, `block:`); a document with
neither is read as a `mechanism` spec, whose loader reports what is missing, located. A
compiled directory is recognised by its design.json's `kind` (the block writes one; a
linkage's or an arm's record has none). This is the only place that dispatches on the
kind of a document: the command line calls the functions below. Every function imports its
format's modules when called: compile never imports pydrake, a cache hit imports nothing heavy.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from compiler.errors import SourceMap, SpecError
from compiler.spec.source import read_spec


@dataclass(frozen=True)
class DocumentFormat:
    name: str
    key: str  # the top-level key of its specs
    records: tuple[str, ...]  # design.json `kind` of its compiled directories
    load_text: Callable[[str, str], Any]  # (text, path) -> the loaded spec
    compile: Callable[[Any], Any]  # loaded -> compiled design
    artifacts: Callable[[Any], dict[str, str]]  # compiled -> files
    describe: Callable[[Any], tuple[str, dict[str, Any], str]]  # `check`: kind, fields, line
    verify: Callable[[Path, Path, Any, bool], Any]  # (models, report dir, compiled, dynamic)


@dataclass(frozen=True)
class Document:
    """A loaded spec of any format: what the command line needs of it."""

    format: DocumentFormat
    loaded: Any
    name: str
    file: str
    source_map: SourceMap


# ---- mechanism: planar linkages and serial arms ----------------------------------------------
def _mechanism_load(text: str, path: str) -> Any:
    from compiler.spec.loader import load_text

    return load_text(text, path)


def _mechanism_compile(loaded: Any) -> Any:
    from compiler.pipeline import compile_spec

    return compile_spec(loaded)


def _mechanism_artifacts(result: Any) -> dict[str, str]:
    from compiler.emit import artifacts

    return artifacts(result)


def _mechanism_describe(result: Any) -> tuple[str, dict[str, Any], str]:
    from compiler.pipeline import ArmCompileResult

    if isinstance(result, ArmCompileResult):
        arm, n = result.spec.arm, len(result.balanced.bodies)
        fields = {"strategy": result.spec.strategy, "bodies": n}
        fields |= {"links": len(arm.links), "discs": len(arm.discs)}
        return (
            "serial-arm",
            fields,
            f"serial arm, {len(arm.links)} links, {len(arm.discs)} discs, {n} bodies balanced, "
            f"strategy {result.spec.strategy}",
        )
    m = result.balanced
    fields = {"strategy": result.spec.balance.strategy, "bodies": len(m.bodies)}
    fields |= {"joints": len(m.joints), "mobility": m.mobility, "cut_joints": list(m.cut_joints)}
    return (
        "planar-linkage",
        fields,
        f"{len(m.bodies)} bodies, {len(m.joints)} joints, mobility {m.mobility}, loops closed "
        f"at {', '.join(m.cut_joints) or '-'}, strategy {result.spec.balance.strategy}",
    )


def _mechanism_verify(models: Path, out: Path, compiled: Any, dynamic: bool) -> Any:
    from compiler.verify.report import verify_directory

    return verify_directory(models, out, compiled=compiled, dynamic=dynamic)


# ---- block -------------------------------------------------------------------------------
def _block_load(text: str, path: str) -> Any:
    from compiler.spec.block import load_block_text

    return load_block_text(text, path)


def _block_compile(loaded: Any) -> Any:
    from compiler.block.block_compile import compile_block

    return compile_block(loaded)


def _block_artifacts(compiled: Any) -> dict[str, str]:
    from compiler.emit.block_design import block_artifacts

    return block_artifacts(compiled)


def _block_verify(models: Path, out: Path, compiled: Any, dynamic: bool) -> Any:
    from compiler.verify.block import verify_block_directory

    return verify_block_directory(models, out, dynamic=dynamic)


def _block_describe(c: Any) -> tuple[str, dict[str, Any], str]:
    fields = {"strategy": "scott-russell", "stages": list(c.systems)}
    return (
        "scott-russell-block",
        fields,
        f"Scott-Russell block, stages {', '.join(c.systems)}, strategy scott-russell",
    )


MECHANISM = DocumentFormat(
    "mechanism",
    "mechanism",
    (),
    _mechanism_load,
    _mechanism_compile,
    _mechanism_artifacts,
    _mechanism_describe,
    _mechanism_verify,
)
BLOCK = DocumentFormat(
    "block",
    "block",
    ("scott-russell-block",),
    _block_load,
    _block_compile,
    _block_artifacts,
    _block_describe,
    _block_verify,
)
FORMATS = (MECHANISM, BLOCK)


def _top_keys(text: str) -> set[str]:
    import yaml

    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except (yaml.YAMLError, RecursionError):
        return set()  # the mechanism loader reports it, located
    if not isinstance(root, yaml.MappingNode):
        return set()
    return {k.value for k, _ in root.value if isinstance(k, yaml.ScalarNode)}


def format_of_text(text: str) -> DocumentFormat:
    keys = _top_keys(text)
    for fmt in FORMATS[1:]:
        if fmt.key in keys and MECHANISM.key not in keys:
            return fmt
    return MECHANISM


def load_text(text: str, path: str) -> Document:
    fmt = format_of_text(text)
    loaded = fmt.load_text(text, path)
    name = loaded.spec.name if fmt is not MECHANISM else loaded.name
    return Document(fmt, loaded, name, path, loaded.source_map)


def load(path: str) -> Document:
    """The spec file at `path`, of whichever format (SpecError, located, on a bad spec)."""
    return load_text(read_spec(path), path)


@dataclass(frozen=True)
class Compiled:
    document: Document
    result: Any
    files: dict[str, str]

    @property
    def name(self) -> str:
        return self.document.name


def compile_document(doc: Document) -> Compiled:
    result = doc.format.compile(doc.loaded)
    return Compiled(doc, result, doc.format.artifacts(result))


def compile_path(path: str) -> Compiled:
    return compile_document(load(path))


def compile_files(path: str) -> tuple[str, dict[str, str]]:
    """(spec name, artifacts) of the spec at `path`: what the compile cache keeps."""
    c = compile_path(path)
    return c.name, c.files


def compile_text(text: str, path: str) -> tuple[str, dict[str, str]]:
    """(spec name, artifacts) of the spec `text` read from `path` (read once by the caller)."""
    c = compile_document(load_text(text, path))
    return c.name, c.files


def format_of_directory(directory: Path) -> DocumentFormat:
    """The format of the compiled design in `directory`, from its design.json's `kind`
    (an unreadable record is the mechanism verifier's to report, located)."""
    from compiler.errors import CompilerError
    from compiler.verify.plan import read_record

    try:
        doc = read_record(Path(directory))
    except CompilerError:  # unreadable, refused (a link), out of bounds: reported there
        return MECHANISM
    kind = doc.get("kind") if isinstance(doc, dict) else None
    for fmt in FORMATS:
        if kind in fmt.records:
            return fmt
    return MECHANISM


def design_name(directory: Path) -> str:
    """The name of the compiled design in `directory` (VerifyInputError if unreadable)."""
    fmt = format_of_directory(directory)
    if fmt is MECHANISM:
        from compiler.verify.arm_check import design_name as mechanism_name

        return mechanism_name(directory)
    from compiler.verify.block import robot_record

    # the whole record is checked before anything is written under the name it gives
    return str(robot_record(Path(directory))["spec"]["name"])  # an identifier


def verify(directory: Path, out_dir: Path, compiled: Compiled | None, dynamic: bool) -> Any:
    """Check the compiled design in `directory` (as it is on disk) in Drake; the report
    goes to `out_dir`. `compiled`: the design the files were just written from, if any."""
    if compiled is not None:
        fmt, result = compiled.document.format, compiled.result
    else:
        fmt, result = format_of_directory(directory), None
    return fmt.verify(Path(directory), Path(out_dir), result, dynamic)


def require_mechanism(path: str, command: str) -> None:
    """`command` takes a planar-linkage spec driven by input joints: a block spec is a
    located error (exit 2) at its top-level key, not a list of missing linkage fields, and
    so is a pose drive (`mechanism.drive`: the robots), at that key."""
    text = read_spec(path)
    fmt = format_of_text(text)
    from compiler.errors import diagnostic
    from compiler.spec.loader import parse_document

    if fmt is MECHANISM:
        data, smap = parse_document(text, path)
        mech = data.get("mechanism") if isinstance(data, dict) else None
        if isinstance(mech, dict) and "drive" in mech:  # a pose drive: not for the studies
            raise SpecError(
                [
                    diagnostic(
                        path,
                        smap,
                        "mechanism.drive",
                        f"{command} takes a linkage driven by input joints (input or "
                        "inputs); a prescribed output trajectory (drive) is not supported there",
                    )
                ]
            )
        return
    _, smap = parse_document(text, path)
    raise SpecError(
        [
            diagnostic(
                path, smap, fmt.key, f"{command} takes a planar-linkage spec, not a {fmt.name} spec"
            )
        ]
    )


def format_of(obj: Any) -> DocumentFormat:
    """The format a loaded spec or a compiled design (of any format) belongs to: the Python
    API's dispatch (compiler.api), as the command line's is on the document's text."""
    from compiler.spec.block import LoadedBlock

    if isinstance(obj, LoadedBlock):
        return BLOCK
    kind = type(obj).__name__
    if kind == "CompiledBlock" and type(obj).__module__ == "compiler.block.block_compile":
        return BLOCK
    return MECHANISM
