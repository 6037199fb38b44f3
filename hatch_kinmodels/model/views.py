"""Plain-text views of a RobotModel: the joint table and the link tree.

Pure functions returning text (ASCII only, so any console can print them); the seed's
``show_*`` helpers and the command line both print these. A name that is empty, has
surrounding spaces or holds a non-printable character is shown as its ``repr``.
"""

from __future__ import annotations

from .robot import Joint, RobotModel


def show_name(name: str) -> str:
    """``name`` as is when it prints cleanly on one line, else its ``repr``."""
    if name and name.isprintable() and name.strip() == name:
        return name
    return repr(name)


def joint_kind(joint: Joint) -> str:
    """The joint's type as the description says it (``ball``, ``floating``, ... for held ones)."""
    return joint.held or joint.type


def format_joint_table(model: RobotModel, roles: dict[str, str] | None = None) -> str:
    """One row per joint: index, type, name, parent, child (description order), and with
    ``roles`` (joint name -> text, e.g. "q3") a last column saying what a model makes of
    each joint."""
    header: tuple[str, ...] = ("#", "type", "name", "parent", "child")
    rows: list[tuple[str, ...]] = [
        (str(i), joint_kind(j), show_name(j.name), show_name(j.parent), show_name(j.child))
        for i, j in enumerate(model.joints)
    ]
    if roles is not None:
        header += ("in the model",)
        rows = [(*row, roles.get(j.name, "")) for row, j in zip(rows, model.joints, strict=True)]
    widths = [max(len(r[k]) for r in [header, *rows]) for k in range(len(header))]
    lines = [
        "  ".join(
            cell.rjust(widths[k]) if k == 0 else cell.ljust(widths[k]) for k, cell in enumerate(r)
        ).rstrip()
        for r in [header, *rows]
    ]
    return "\n".join(lines)


def format_tree(
    model: RobotModel,
    start: str | None = None,
    max_depth: int | None = None,
    marks: dict[str, str] | None = None,
) -> str:
    """The link tree below ``start`` (default: the root), ``max_depth`` link levels deep.

    Each child line reads ``<joint> (<type>) -> <link>``. ``max_depth=0`` shows
    ``start`` alone; None shows everything. Unknown ``start``: DescriptionError.
    ``marks`` (joint or link name -> text) are shown in brackets after the names, e.g.
    ``[q2]`` on a joint variable and ``[frame]`` on a selected link.
    """
    marks = marks or {}

    def mark(name: str) -> str:
        return f"  [{marks[name]}]" if marks.get(name) else ""

    if max_depth is not None and max_depth < 0:
        raise ValueError(f"max_depth must be None or >= 0, got {max_depth!r}")
    top = model.root if start is None else start
    model.link(top)
    lines = [show_name(top) + mark(top)]

    # iterative depth-first walk (a deep chain must not hit the recursion limit);
    # a stack item is a line to emit (str) or a link to expand (link, prefix, depth)
    stack: list[str | tuple[str, str, int]] = [(top, "", 0)]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            lines.append(item)
            continue
        link, prefix, depth = item
        if max_depth is not None and depth >= max_depth:
            continue
        children = model.child_joints(link)
        for k in range(len(children) - 1, -1, -1):
            joint, last = children[k], k == len(children) - 1
            stack.append((joint.child, prefix + ("    " if last else "|   "), depth + 1))
            joint_mark = f" [{marks[joint.name]}]" if marks.get(joint.name) else ""
            stack.append(
                f"{prefix}{'`-- ' if last else '|-- '}{show_name(joint.name)} "
                f"({joint_kind(joint)}){joint_mark} -> {show_name(joint.child)}{mark(joint.child)}"
            )
    return "\n".join(lines)


def selection_marks(
    model: RobotModel, base: str, tip: str, frames: tuple[str, ...], floating: bool = False
) -> tuple[dict[str, str], dict[str, str]]:
    """What a model of ``base``, ``tip`` and ``frames`` makes of each joint and link:
    (marks for :func:`format_tree`, roles for :func:`format_joint_table`). A floating base
    takes q0-q6 (its pose: the joint that carries it, when the description has one), the
    joints q7 on."""
    selection = model.select(base, tip, frames)
    index, at = {}, 7 if floating else 0  # where each variable starts in q
    for name in selection.variables:
        index[name] = at
        at += model.joint(name).nq
    roles: dict[str, str] = {}
    above = model.parent_joint(base) if floating else None
    if above is not None and above.held in ("free", "floating"):
        roles[above.name] = "q0-q6 (floating base)"
    for joint in selection.moving:
        if joint.name in index and joint.ball:
            roles[joint.name] = f"q{index[joint.name]}-q{index[joint.name] + 3}"
        elif joint.name in index:
            roles[joint.name] = f"q{index[joint.name]}"
        else:
            leader = model.mimic_root(joint)[0]
            roles[joint.name] = f"follows q{index[leader]}"
    marks = dict(roles)
    links: dict[str, list[str]] = {}
    for name in frames:
        links.setdefault(name, []).append("frame")
    links.setdefault(base, []).insert(0, "base")
    links.setdefault(tip, []).insert(0, "tip")
    marks.update({name: ", ".join(labels) for name, labels in links.items()})
    return marks, roles
