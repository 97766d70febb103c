#!/usr/bin/env python3
"""Checks that the product's pages describe imd as it is, not how it came about: README.md and
docs/*.md may not refer to numbered past work (a session, an issue, #NN), to earlier defaults
("previous default", "used to", "of then", "before X landed"), or to a commit, except where a
figure says what it was measured on. make test runs it (docs.history).

Commit hashes (7 to 40 hex digits, at least one letter and one digit) are allowed
- anywhere in docs/experiments.md, the page of how each figure came about;
- right after "measured on" (optionally "main"), as a results table's provenance;
- right after `--rev`, as bench/against_revision.sh's argument.
Numbered past work and earlier defaults are refused on every page, experiments.md included:
that page names commits and dates instead.

    scripts/check-doc-history.py [ROOT]
"""
import pathlib
import re
import sys

HISTORY_PAGE = "docs/experiments.md"
HASH = re.compile(r"(?<![\w./#-])(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}(?![\w-])")
HASH_ALLOWED_AFTER = re.compile(r"(measured on(\s+main)?|--rev)[\s`(]*$", re.IGNORECASE)
REFERENCES = [
    (re.compile(r"\bsessions?\s+\d+", re.IGNORECASE), "a numbered session"),
    (re.compile(r"\bsession'?s\b", re.IGNORECASE), "a session"),
    (re.compile(r"\b(issue|ticket|PR|pull request)s?\s+#?\d+", re.IGNORECASE), "a numbered issue"),
    (re.compile(r"(?<![\w&/])#\d+\b"), "a numbered issue (#NN)"),
    (re.compile(r"\bprevious defaults?\b", re.IGNORECASE), "the previous default"),
    (re.compile(r"\b(?<!is )(?<!are )(?<!be )(?<!been )(?<!being )(?<!was )(?<!were )used to\b", re.IGNORECASE),
     "what imd used to do"),
    (re.compile(r"\b(defaults?|options?|code|tree) of then\b", re.IGNORECASE), "the defaults of then"),
    (re.compile(r"\bbefore [^.;:]{1,40}\blanded\b", re.IGNORECASE), "before something landed"),
]


def problems(page, text, history_page):
    """(line number, what, the matched text) for each reference the page may not make."""
    found = []
    for number, line in enumerate(text.split("\n"), 1):
        for pattern, what in REFERENCES:
            for match in pattern.finditer(line):
                found.append((number, what, match.group(0)))
        if history_page:
            continue
        for match in HASH.finditer(line):
            if not HASH_ALLOWED_AFTER.search(line[:match.start()]):
                found.append((number, "a commit outside a 'measured on' context", match.group(0)))
    return found


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    failures = 0
    for page in pages:
        name = page.relative_to(root).as_posix()
        for number, what, text in problems(page, page.read_text(encoding="utf-8"), name == HISTORY_PAGE):
            print(f"{name}:{number}: {what}: '{text}' (history goes to {HISTORY_PAGE}, by date and commit)",
                  file=sys.stderr)
            failures += 1
    print(f"check-doc-history: {len(pages)} pages, {failures} references to past work")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
