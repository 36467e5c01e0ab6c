#!/usr/bin/env python3
"""Holds a tutorial page to its code and to what the code prints, as Eigen's manual does.

A page (Markdown) marks its blocks:

    <!-- code: examples/hybrid_model.cpp -->      the next fenced block is that file, verbatim
    <!-- output: hybrid_model -->                 the next fenced block is what the program named
                                                   hybrid_model prints on stdout

Usage: check_tutorial.py PAGE.md --root SOURCE_DIR NAME=COMMAND... [--update]

Each NAME=COMMAND runs COMMAND (split on spaces) for the output blocks named NAME. The check fails,
with a diff, if a code block differs from its file or an output block from the program's output.
In an output block, <time> stands for a wall-clock figure (a number the machine decides) and
matches any number. --update rewrites the page's blocks from the files and programs instead.
"""
import difflib
import re
import subprocess
import sys

MARKER = re.compile(r"^<!-- (code|output): (\S+) -->\s*$")
NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def blocks(lines):
    """(kind, name, first, last) for each marked block: lines first..last-1 are its body."""
    out = []
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if m:
            j = i + 1
            if j >= len(lines) or not lines[j].startswith("```"):
                raise SystemExit(f"line {i + 1}: a marker must be followed by a fenced block")
            k = j + 1
            while k < len(lines) and lines[k].rstrip() != "```":
                k += 1
            if k == len(lines):
                raise SystemExit(f"line {j + 1}: the fenced block is not closed")
            out.append((m.group(1), m.group(2), j + 1, k))
            i = k
        i += 1
    return out


def matches(expected, actual):
    if len(expected) != len(actual):
        return False
    for e, a in zip(expected, actual):
        pattern = "^" + re.escape(e).replace(re.escape("<time>"), NUMBER) + "$"
        if not re.match(pattern, a):
            return False
    return True


def main(argv):
    update = "--update" in argv
    argv = [a for a in argv if a != "--update"]
    page, rest = argv[0], argv[1:]
    root = "."
    commands = {}
    while rest:
        a = rest.pop(0)
        if a == "--root":
            root = rest.pop(0)
        else:
            name, _, command = a.partition("=")
            commands[name] = command.split()
    with open(page) as f:
        lines = f.read().split("\n")
    failures = []
    replacements = []
    outputs = {}
    for kind, name, first, last in blocks(lines):
        body = lines[first:last]
        if kind == "code":
            with open(f"{root}/{name}") as f:
                want = f.read().rstrip("\n").split("\n")
            ok = body == want
        else:
            if name not in commands:
                raise SystemExit(f"{page}: no command given for the output block '{name}' (pass {name}=COMMAND)")
            if name not in outputs:
                done = subprocess.run(commands[name], capture_output=True, text=True, timeout=600)
                if done.returncode != 0:
                    failures.append(f"{name} exited with {done.returncode}:\n{done.stderr}")
                outputs[name] = done.stdout.rstrip("\n").split("\n")
            want = outputs[name]
            ok = matches(body, want)
        if not ok:
            if update:
                replacements.append((first, last, want))
            else:
                diff = "\n".join(difflib.unified_diff(body, want, f"{page} ({kind} {name})", f"{kind} {name} now", lineterm=""))
                failures.append(diff)
    if update:
        for first, last, want in reversed(replacements):
            lines[first:last] = want
        with open(page, "w") as f:
            f.write("\n".join(lines))
        print(f"{page}: {len(replacements)} blocks rewritten")
        return 0
    for f in failures:
        print(f)
    n = len(blocks(lines))
    print(f"{page}: {n - len(failures)} of {n} blocks as the code and its output are" + ("" if not failures else " (FAILED)"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
