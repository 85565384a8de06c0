#!/usr/bin/env python3
"""Put a generated section into a markdown file between a script's markers.

    put_section.py FILE NAME SECTION

The text between `<!-- NAME: begin -->` and `<!-- NAME: end -->` in FILE is replaced by SECTION
(the markers kept); without the markers, they and SECTION are appended (FILE is created with a
`# Benchmarks` title if it does not exist). What the benchmark and evolution scripts write into
docs/ goes through here, so no table there is typed by hand.
"""
import sys

path, name, section = sys.argv[1:]
begin, end = f"<!-- {name}: begin -->", f"<!-- {name}: end -->"
block = f"{begin}\n{section.strip()}\n{end}"
try:
    text = open(path).read()
except FileNotFoundError:
    text = "# Benchmarks\n"
if begin in text and end in text:
    head, rest = text.split(begin, 1)
    text = head + block + rest.split(end, 1)[1]
else:
    text = text.rstrip("\n") + "\n\n" + block + "\n"
open(path, "w").write(text)
