"""Every name an emitted SDFormat model holds, and the rules they obey, in one place.

The SDF emitter names generated elements with these functions, and the loader checks a
spec's names against the same functions before anything is compiled, so the two cannot
drift apart. SDFormat's rules: the links and joints of a model share one namespace (a joint
may not be named like a link), the visuals of a link share one, and `world`, `__model__`
and any name of four or more characters that begins and ends with `__` are its own.

Generated names:
- the joint welding `ground` to the world: `WELD_JOINT`;
- a counterweight: a link `<body>__cw` (`<body>__cw2`, ... for more on one body) welded by
  the joint `<link>_weld`, with the visual `<link>_disc`;
- a counter-rotation disc: a link named like the counter-rotation, on the joint
  `<disc>__axle` to its carrier;
- visuals: `<body>_bar<i>` (outline), `<body>_block` (a one-point body), `<body>_pin_<point>`
  (a revolute joint's pin), `<joint>_rail` (a prismatic joint's guide, on the guide's body);
- the joints and points an Assur group adds are chosen by `fresh`, clear of every name the
  mechanism already holds.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

WELD_JOINT = "ground_weld"
RESERVED = frozenset({"world", "__model__"})
RESERVED_RULE = "world, __model__ and names that begin and end with __"


def is_reserved(name: str) -> bool:
    """SDFormat's reserved names (libsdformat's isReservedName)."""
    return name in RESERVED or (len(name) >= 4 and name.startswith("__") and name.endswith("__"))


def counterweight_link(body: str, index: int = 0) -> str:
    return f"{body}__cw" if index == 0 else f"{body}__cw{index + 1}"


def counterweight_weld(link: str) -> str:
    return f"{link}_weld"


def counterweight_disc(link: str) -> str:
    return f"{link}_disc"


def disc_axle(disc: str) -> str:
    """The revolute joint of a counter-rotation disc on its carrier (the disc is a link
    named like the counter-rotation itself)."""
    return f"{disc}__axle"


def bar_visual(body: str, index: int) -> str:
    return f"{body}_bar{index}"


def block_visual(body: str) -> str:
    return f"{body}_block"


def pin_visual(body: str, point: str) -> str:
    return f"{body}_pin_{point}"


def rail_visual(joint: str) -> str:
    return f"{joint}_rail"


def fresh(taken: set[str], want: str) -> str:
    """`want`, or `want` followed by as many `_` as make it new; added to `taken`."""
    name = want
    while name in taken:
        name += "_"
    taken.add(name)
    return name


Named = tuple[str, str]  # (name, where it is declared: a field path of the spec)


def model_name_problems(
    links: Sequence[Named],
    joints: Sequence[Named],
    counterweights: Iterable[str],
    rails: Iterable[tuple[str, str, Sequence[tuple[str, str, str]]]] = (),
) -> list[tuple[str, str]]:
    """(field, message) for every declared name the emitted model could not hold.

    `links`: the bodies (ground and the added links included) and `joints`, each with its
    field; `counterweights`: the bodies that get a counterweight; `rails`: for each
    prismatic joint (name, field, [(body, point, point field)] of the points on the bodies
    it connects), whose pin visuals share a link with its rail.
    """
    problems: list[tuple[str, str]] = []
    generated: list[tuple[str, str]] = [(WELD_JOINT, "the joint that welds ground to the world")]
    for body in counterweights:
        link = counterweight_link(body)
        generated.append((link, f"the counterweight link of {body}"))
        generated.append((counterweight_weld(link), f"the weld of {body}'s counterweight"))
    first: dict[str, str] = {name: what for name, what in generated}
    declared = [(n, f, f"body {n}") for n, f in links] + [(n, f, f"joint {n}") for n, f in joints]
    for name, field, what in declared:
        if is_reserved(name):
            problems.append((field, f"{name!r} is reserved in SDFormat ({RESERVED_RULE})"))
        elif name in first:
            problems.append(
                (
                    field,
                    f"{what} would have the same name as {first[name]} in the SDFormat model "
                    "(links and joints share one namespace): rename it",
                )
            )
        else:
            first[name] = what
    for joint, _, pins in rails:
        for body, point, field in pins:
            if pin_visual(body, point) == rail_visual(joint):
                problems.append(
                    (
                        field,
                        f"the pin visual of {body}.{point} would have the same name as the "
                        f"rail of joint {joint} ({rail_visual(joint)!r}): rename the point",
                    )
                )
    return problems
