#!/usr/bin/env python3
"""Checks that every relative link and image in README.md and docs/*.md resolves: the file
exists, and a `#fragment` names a heading of the target page (GitHub's anchors). Links inside
code are not links. Web links are not fetched (CI has no network). make test runs it (docs.links).

    scripts/check-doc-links.py [ROOT]
"""
import functools
import pathlib
import re
import sys

LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def outside_fences(text):
    """(line number, line) of the page's lines outside fenced code."""
    inside = False
    for number, line in enumerate(text.split("\n"), 1):
        if FENCE.match(line):
            inside = not inside
        elif not inside:
            yield number, line


def prose_lines(text):
    """The page's lines outside fenced code, with inline code spans blanked."""
    for number, line in outside_fences(text):
        yield number, re.sub(r"`[^`]*`", lambda m: " " * len(m.group(0)), line)


@functools.lru_cache(maxsize=None)
def anchors(page):
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens, -1, -2 ... for repeats."""
    seen = {}
    result = set()
    for _, line in outside_fences(page.read_text(encoding="utf-8")):
        heading = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not heading:
            continue
        slug = re.sub(r"[^\w\- ]", "", heading.group(1).replace("`", "").lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        result.add(slug if n == 0 else f"{slug}-{n}")
    return result


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    broken = []
    checked = 0
    for page in pages:
        for number, line in prose_lines(page.read_text(encoding="utf-8")):
            for match in LINK.finditer(line):
                target = match.group(1)
                if re.match(r"^[a-z]+:", target):
                    continue  # http:, https:, mailto:
                path, _, fragment = target.partition("#")
                resolved = (page.parent / path).resolve() if path else page
                where = f"{page.relative_to(root)}:{number}: {target}"
                checked += 1
                if not resolved.exists():
                    broken.append(f"{where}: no such file {resolved}")
                elif fragment and resolved.suffix == ".md" and fragment not in anchors(resolved):
                    broken.append(f"{where}: no heading with anchor #{fragment} in {resolved.relative_to(root)}")
    for b in broken:
        print(b, file=sys.stderr)
    print(f"check-doc-links: {checked} links in {len(pages)} pages, {len(broken)} broken")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
