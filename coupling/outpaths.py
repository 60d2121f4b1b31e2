"""Output paths checked before any work: a file argument must not be a folder, a folder
argument must not be a file, and no existing ancestor of either may be a plain file.

Both raise ``ValueError`` naming the option and the path (one line through ``rve``);
missing folders are left to the command (most create them).
"""

from __future__ import annotations

from pathlib import Path


def _file_ancestor(path: Path) -> Path | None:
    """The nearest existing ancestor of ``path`` when it is not a folder, else None."""
    for parent in path.parents:
        if parent.exists():
            return None if parent.is_dir() else parent
    return None


def check_output_file(path, option: str = "--out") -> Path:
    """``path`` as a Path, refused if it is a folder or lies under a plain file."""
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{option} = {str(p)!r} is a folder; allowed a file path")
    bad = _file_ancestor(p)
    if bad is not None:
        raise ValueError(f"{option} = {str(p)!r}: {str(bad)!r} is a file, not a folder")
    return p


def check_output_folder(path, option: str = "--out") -> Path:
    """``path`` as a Path, refused if it is a plain file or lies under one."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{option} = {str(p)!r} is a file; allowed a folder")
    bad = _file_ancestor(p)
    if bad is not None:
        raise ValueError(f"{option} = {str(p)!r}: {str(bad)!r} is a file, not a folder")
    return p
