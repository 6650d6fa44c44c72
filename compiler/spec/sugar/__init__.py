"""Spec-layer shorthands that expand into plain bodies and joints before validation.

`expand` runs on the parsed YAML tree (plain data and its source map, after stage 1 of the
loader, compiler/spec/yaml_source.py) and returns the tree a spec written out in full
would have, with the source map extended to every generated field (located at the
shorthand's line in the user's file) and `origins`, which `relabel` uses to word the
diagnostics of the generated fields in terms of the shorthand (`leg 2: ...`). Nothing is
executed: the expansion copies, renames and rotates values.

Shorthands: `mechanism.legs` (a leg written once and repeated about an axis,
compiler/spec/sugar/legs.py); a serial arm's `dh:` rows (compiler/spec/sugar/dh.py, run
by the arm loader after validation, as a DH row's pose needs its units parsed).
`balance check --expanded` prints the expanded tree (compiler/spec/sugar/emit.py).
"""

from __future__ import annotations

from compiler.spec.sugar.legs import Expansion, Origin, expand, relabel

__all__ = ["Expansion", "Origin", "expand", "relabel"]
