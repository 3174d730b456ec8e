#!/usr/bin/env python3
"""Lists C++ functions longer than a limit, longest first, and fails when more than ALLOWED of
them are over WARN lines or any is over MAX lines.

    .ci/function-lengths.py [--warn 80] [--max 100] [--allowed 3] FILE...

A function is a definition that starts in column 0 (the project's namespaces are not indented)
and is counted from its first line to its closing brace."""
import argparse
import re
import sys

SKIP = re.compile(r"^(namespace|struct|class|enum|union|extern|template\s*<[^>]*>\s*(struct|class)|#|//|}|using|typedef)")


def strip(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split("//")[0]


def functions(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and not SKIP.match(line) and "(" in line:
            start = i
            j, depth, opened = i, 0, False
            while j < len(lines):
                text = strip(lines[j])
                if not opened and ";" in text and "{" not in text:
                    break  # a declaration
                for ch in text:
                    if ch == "{":
                        depth += 1
                        opened = True
                    elif ch == "}":
                        depth -= 1
                if opened and depth <= 0:
                    name = re.sub(r"\(.*", "", line).split()[-1] if line.split() else "?"
                    yield j - start + 1, name, start + 1
                    break
                j += 1
            i = j + 1 if opened else i + 1
        else:
            i += 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--warn", type=int, default=80)
    ap.add_argument("--max", type=int, default=100)
    ap.add_argument("--allowed", type=int, default=3)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    found = []
    for f in a.files:
        found += [(n, name, f, line) for n, name, line in functions(f)]
    long = sorted([x for x in found if x[0] > a.warn], reverse=True)
    for n, name, f, line in long:
        print(f"{n:4d} {f}:{line} {name}")
    over = [x for x in long if x[0] > a.max]
    ok = not over and len(long) <= a.allowed
    print(f"{len(long)} functions over {a.warn} lines (at most {a.allowed}), {len(over)} over {a.max} (none)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
