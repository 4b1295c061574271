#!/usr/bin/env python3
"""Checks that no function body in src/ is longer than a limit (default 150 lines), so that
each step of the pipeline stays a function one can read whole. Counts the lines from a
function's opening brace to its closing one, with braces in comments, strings and
character literals ignored; lambdas count as functions too. Prints each one over the
limit and exits 1 if there is one.
  scripts/check_function_length.py [REPO (default: the repository of this script)] [LIMIT]"""
import pathlib
import re
import sys

COMMENT = re.compile(r"//.*")
STRING = re.compile(r'"(\\.|[^"\\])*"')
CHAR = re.compile(r"'(\\.|[^'\\])'")
# The line that opens a function body: a parameter list's ")" (then qualifiers) before "{",
# and not a control statement or a type's body.
OPENS_FUNCTION = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>, ]+)?\s*\{")
CONTROL = re.compile(r"(if|for|while|switch|else|do|namespace|class|struct|catch)\b")


def long_functions(path, limit):
    found = []
    stack = []
    in_block_comment = False
    for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace").split("\n"), 1):
        code = line
        if in_block_comment:
            if "*/" not in code:
                continue
            code = code.split("*/", 1)[1]
            in_block_comment = False
        code = CHAR.sub("''", STRING.sub('""', COMMENT.sub("", code)))
        if "/*" in code:
            code, rest = code.split("/*", 1)
            in_block_comment = "*/" not in rest
        for ch in code:
            if ch == "{":
                stack.append((number, line.strip()))
            elif ch == "}" and stack:
                start, text = stack.pop()
                length = number - start + 1
                if length > limit and OPENS_FUNCTION.search(text) and not CONTROL.match(text):
                    found.append((length, start, text[:80]))
    return found


def main():
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    limit = int(sys.argv[2]) if len(sys.argv) > 2 else 150
    files = sorted(p for p in (repo / "src").rglob("*") if p.suffix in (".cpp", ".h"))
    bad = 0
    for f in files:
        for length, start, text in long_functions(f, limit):
            print(f"{f.relative_to(repo)}:{start}: {length} lines (at most {limit}): {text}")
            bad += 1
    print(f"check_function_length: {len(files)} files, {bad} function(s) over {limit} lines")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
