#!/usr/bin/python3
"""Fail on an #include that runs against fragkit's data flow:
case -> solver -> history -> analysis -> render -> apps and python (ARCHITECTURE.md, "Data flow").

Each source file belongs to a module by its folder; each module may include its own files and
those of the modules listed for it. The vocabulary (solver/types.h, material.h, events.h,
rigid_motion.h, components.h, laws/) is what every module shares without the solver's machinery.
    check_includes.py SOURCE_DIR"""
import os
import re
import sys

VOCABULARY = {"solver/types.h", "solver/material.h", "solver/events.h", "solver/rigid_motion.h",
              "solver/components.h"}

# module -> the modules it may include (besides itself and the vocabulary)
ALLOWED = {
    "vocabulary": set(),
    "solver": set(),
    "case": {"solver"},
    "history": set(),
    "run": {"solver", "case", "history"},
    "interop": {"solver", "history"},
    "analysis": {"history"},
    "render": {"history", "analysis"},
    "apps": {"solver", "case", "history", "run", "interop", "analysis", "render"},
    "python": {"solver", "case", "history", "run", "interop", "analysis", "render", "apps"},
}


def module_of(path):
    """The module of a path relative to the source root, or None for other folders."""
    if path in VOCABULARY or path.startswith("solver/laws/"):
        return "vocabulary"
    for sub in ("case", "history", "run", "interop"):
        if path.startswith(f"solver/{sub}/"):
            return sub
    top = path.split("/", 1)[0]
    if top == "solver":
        return "solver"
    if top in ("analysis", "render", "apps", "python"):
        return top
    return None


def resolve(root, including, name):
    """An include's path relative to the root: beside the including file, or from the root."""
    here = os.path.normpath(os.path.join(os.path.dirname(including), name))
    if os.path.exists(os.path.join(root, here)):
        return here
    if os.path.exists(os.path.join(root, name)):
        return os.path.normpath(name)
    return None


def main():
    root = sys.argv[1]
    include = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
    bad, checked = [], 0
    for top in ("solver", "analysis", "render", "apps", "python"):
        for d, _, files in os.walk(os.path.join(root, top)):
            for f in files:
                if not f.endswith((".h", ".cpp")):
                    continue
                rel = os.path.relpath(os.path.join(d, f), root)
                mine = module_of(rel)
                for n, line in enumerate(open(os.path.join(root, rel), encoding="utf-8"), 1):
                    m = include.match(line)
                    if not m:
                        continue
                    target = resolve(root, rel, m.group(1))
                    if target is None:
                        continue  # a generated or system header
                    theirs = module_of(target)
                    checked += 1
                    if theirs in (None, mine, "vocabulary") or theirs in ALLOWED[mine]:
                        continue
                    bad.append(f"{rel}:{n}: {mine} includes {target} ({theirs}), against the data flow")
    for b in bad:
        print(b)
    print(f"include direction: {checked - len(bad)} passed, {len(bad)} failed")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
