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


def format_joint_table(model: RobotModel) -> str:
    """One row per joint: index, type, name, parent, child (description order)."""
    header = ("#", "type", "name", "parent", "child")
    rows = [
        (str(i), joint_kind(j), show_name(j.name), show_name(j.parent), show_name(j.child))
        for i, j in enumerate(model.joints)
    ]
    widths = [max(len(r[k]) for r in [header, *rows]) for k in range(len(header))]
    lines = [
        "  ".join(
            cell.rjust(widths[k]) if k == 0 else cell.ljust(widths[k]) for k, cell in enumerate(r)
        ).rstrip()
        for r in [header, *rows]
    ]
    return "\n".join(lines)


def format_tree(model: RobotModel, start: str | None = None, max_depth: int | None = None) -> str:
    """The link tree below ``start`` (default: the root), ``max_depth`` link levels deep.

    Each child line reads ``<joint> (<type>) -> <link>``. ``max_depth=0`` shows
    ``start`` alone; None shows everything. Unknown ``start``: DescriptionError.
    """
    if max_depth is not None and max_depth < 0:
        raise ValueError(f"max_depth must be None or >= 0, got {max_depth!r}")
    top = model.root if start is None else start
    model.link(top)
    lines = [show_name(top)]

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
            stack.append(
                f"{prefix}{'`-- ' if last else '|-- '}{show_name(joint.name)} "
                f"({joint_kind(joint)}) -> {show_name(joint.child)}"
            )
    return "\n".join(lines)
