#!/usr/bin/env python3
"""Runs the README's code blocks marked runnable, as written, and checks its excerpts.

A fenced block right under a `<!-- runnable -->` line is run from ROOT (the repository, after
`make demo`): `sh` blocks with bash -e -o pipefail, `python` blocks with PYTHON and
PYTHONPATH=build/python, as the README tells a reader to. A block under `<!-- excerpt of FILE -->`
must be FILE's lines, in order (indentation aside), so the quoted code is code that builds.
make test runs this in a scratch root holding a short demo (tests/docs/readme_test.sh).

    scripts/readme-blocks.py [--root ROOT] [--python PYTHON] [README]
"""
import argparse
import os
import pathlib
import re
import subprocess
import sys
import time

MARK = re.compile(r"^<!--\s*(runnable|excerpt of (\S+))\s*-->\s*$")
FENCE = re.compile(r"^```(\w*)\s*$")


def marked_blocks(lines):
    """(line number, mark, excerpt file, language, text) for each marked fenced block."""
    blocks = []
    for i, line in enumerate(lines):
        mark = MARK.match(line)
        if not mark:
            continue
        fence = FENCE.match(lines[i + 1]) if i + 1 < len(lines) else None
        if not fence:
            raise SystemExit(f"README:{i + 1}: a mark must stand right above a code fence")
        end = next((j for j in range(i + 2, len(lines)) if lines[j].startswith("```")), None)
        if end is None:
            raise SystemExit(f"README:{i + 2}: the code fence is never closed")
        blocks.append((i + 3, mark.group(1).split()[0], mark.group(2), fence.group(1), "\n".join(lines[i + 2:end]) + "\n"))
    return blocks


def check_excerpt(number, text, path):
    source = [l.strip() for l in path.read_text(encoding="utf-8").split("\n")]
    at = 0
    for offset, line in enumerate(text.split("\n")):
        if not line.strip():
            continue
        while at < len(source) and source[at] != line.strip():
            at += 1
        if at == len(source):
            return f"README:{number + offset}: not in {path} (in order): {line.strip()}"
        at += 1
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", default=".")
    parser.add_argument("--python", default="python3")
    parser.add_argument("readme", nargs="?", default=str(pathlib.Path(__file__).resolve().parent.parent / "README.md"))
    args = parser.parse_args()
    root = pathlib.Path(args.root).resolve()
    if not root.is_dir():
        raise SystemExit(f"readme-blocks: --root {root} is not a folder")
    readme = pathlib.Path(args.readme)
    blocks = marked_blocks(readme.read_text(encoding="utf-8").split("\n"))
    env = dict(os.environ, PYTHONPATH=str(root / "build" / "python"), PYTHONDONTWRITEBYTECODE="1")
    failures = 0
    runs = 0
    for number, mark, excerpt, language, text in blocks:
        if mark == "excerpt":
            problem = check_excerpt(number, text, readme.parent / excerpt)
            print(f"readme-blocks: README:{number}: excerpt of {excerpt}: {'ok' if not problem else 'STALE'}")
            if problem:
                print(problem, file=sys.stderr)
                failures += 1
            continue
        if language == "sh":
            command = ["bash", "-e", "-o", "pipefail", "-c", text]
        elif language == "python":
            command = [args.python, "-"]
        else:
            raise SystemExit(f"README:{number}: a runnable block is sh or python, not {language!r}")
        start = time.monotonic()
        result = subprocess.run(command, cwd=root, env=env, input=text if language == "python" else None,
                                text=True, capture_output=True)
        runs += 1
        status = "ok" if result.returncode == 0 else f"FAILED (exit {result.returncode})"
        print(f"readme-blocks: README:{number}: {language} block, {time.monotonic() - start:.1f} s: {status}")
        if result.returncode != 0:
            failures += 1
            print(text, result.stdout[-3000:], result.stderr[-3000:], sep="\n", file=sys.stderr)
    print(f"readme-blocks: {runs} runnable blocks and {len(blocks) - runs} excerpts, {failures} failed")
    return 1 if failures or not blocks else 0


if __name__ == "__main__":
    sys.exit(main())
