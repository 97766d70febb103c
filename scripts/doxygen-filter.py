#!/usr/bin/env python3
"""Doxygen's INPUT_FILTER for imd's headers: reads a header's plain `//` comments as documentation.

The headers keep the house style (brief `//` comments saying what and why); this turns them into
Doxygen's forms on the fly, so the reference is built from the same words the code is read by:
- the comment block that opens a header (after `#pragma once`) documents the file (`/// @file`);
- a `//` block on its own lines documents the declaration after it (`///`);
- a `//` comment after a declaration (`;` or `,` before it) or after a one-line definition
  (`{ ... }`) documents it (`///<`).
Doxygen reads the filtered text; the line count is unchanged, so its warnings name real lines.
"""
import re
import sys

OWN_LINE = re.compile(r"^(\s*)//(?!/)( ?)(.*)$")
TRAILING = re.compile(r"^(.*[;,]|\s*[^}\s].*\{.*\})(\s+)//(?!/) ?(.*)$")


def filtered(lines):
    out = [line if line.endswith("\n") else line + "\n" for line in lines]
    # The opening block: `#pragma once` (which Doxygen does not need) becomes `/// @file`, so the
    # block right under it documents the file.
    first = next((i for i, l in enumerate(lines) if l.strip()), None)
    in_file_block = first is not None and lines[first].strip() == "#pragma once"
    if in_file_block:
        out[first] = "/// @file\n"
    for number in range(0 if first is None else first + 1, len(lines)):
        line = out[number]
        own = OWN_LINE.match(line)
        if in_file_block and own:
            out[number] = f"/// {own.group(3)}\n"
            continue
        in_file_block = False
        if own:
            out[number] = f"{own.group(1)}///{own.group(2)}{own.group(3)}\n"
            continue
        trailing = TRAILING.match(line)
        if trailing and trailing.group(1).count('"') % 2 == 0:  # the // is not inside a string
            out[number] = f"{trailing.group(1)}{trailing.group(2)}///< {trailing.group(3)}\n"
    return out


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        sys.stdout.write("".join(filtered(f.readlines())))
