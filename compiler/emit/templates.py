"""The Jinja environment shared by every emitter: strict, with one filter per target."""

from __future__ import annotations

from functools import cache
from importlib import resources

import jinja2

from compiler.emit.escape import fmt_exact, fmt_position, latex_escape, py_literal, xml_escape


def _load(name: str) -> str:
    return resources.files("compiler.templates").joinpath(name).read_text(encoding="utf-8")


@cache
def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FunctionLoader(_load),
        undefined=jinja2.StrictUndefined,
        autoescape=False,  # each target escapes through its own filter below
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["xml"] = xml_escape
    env.filters["tex"] = latex_escape
    env.filters["py"] = py_literal
    # numbers of the model files (SDFormat): exact doubles, so a check from the file alone
    # reaches the compiler's ratios (LaTeX rounds through fmt in compiler.emit.latex)
    env.filters["num"] = fmt_exact
    env.filters["pos"] = fmt_position
    return env


def render(template: str, **context: object) -> str:
    return environment().get_template(template).render(**context)
