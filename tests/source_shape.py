#!/usr/bin/env python3
"""The guide's shape of a source file (issue 21 part 4): lines of at most 120 characters, files of
about 400 lines at most (420: a file past it has more than one job; split it, do not squeeze it).
Checks every tracked C++ and Python file (in a tree without git: every one outside build trees and hidden folders).
Fails naming each file and line that breaks a rule.
Usage: source_shape.py SOURCE_DIR"""
import pathlib
import subprocess
import sys

MAX_COLUMNS = 120
MAX_LINES = 420
SUFFIXES = {".h", ".cc", ".py"}


def sources(root):
    """The tracked sources when the tree is a git checkout (build trees, whatever their names, are
    not tracked); otherwise every source below it outside hidden folders and build trees."""
    try:
        listed = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--", "*.h", "*.cc", "*.py"],
                                capture_output=True, check=True).stdout.decode().split("\0")
        for rel in sorted(r for r in listed if r):
            if (root / rel).is_file():
                yield root / rel, pathlib.Path(rel)
        return
    except (OSError, subprocess.CalledProcessError):
        pass
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root)
        if any(part.startswith(".") or part == "build" or part.startswith("build-") or part == "__pycache__"
               for part in rel.parts):
            continue
        if p.is_file() and p.suffix in SUFFIXES:
            yield p, rel


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    root = pathlib.Path(argv[1]).resolve()
    errors, files = [], 0
    for p, rel in sources(root):
        files += 1
        lines = p.read_text(encoding="utf-8").split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        for n, line in enumerate(lines, 1):
            if len(line) > MAX_COLUMNS:
                errors.append(f"{rel}:{n}: {len(line)} characters, more than {MAX_COLUMNS}")
        if len(lines) > MAX_LINES:
            errors.append(f"{rel}: {len(lines)} lines, more than {MAX_LINES}")
    for e in errors:
        print(e)
    if files == 0:
        print(f"{root}: no C++ or Python sources found")
        return 1
    print(f"{files} files checked: {len(errors)} break the shape (lines <= {MAX_COLUMNS} characters, "
          f"files <= {MAX_LINES} lines)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
