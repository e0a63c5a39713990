#!/usr/bin/python3
"""Counts the dots in a PDF's content streams, after inflating them, and prints the count. A dot
is a closed subpath or a rectangle: stipple draws a round dot as a stroke with round caps of a
single point closed, `x y m h` (Cairo closed each filled circle with `h` too), and a square dot
as `x y w h re`; the paper is a rectangle filled on its own line, `re f`, and is not a dot. A
zero-length subpath `x y m x y l` (how other writers draw stroked dots) counts too."""
import re
import sys
import zlib

data = open(sys.argv[1], "rb").read()
count = 0
for m in re.finditer(rb"stream\r?\n(.*?)\r?\nendstream", data, re.S):
    body = m.group(1)
    try:
        body = zlib.decompress(body)
    except zlib.error:
        pass
    count += len(re.findall(rb"(?<![A-Za-z])h(?![A-Za-z])", body))
    count += len(re.findall(rb"(?<![A-Za-z])re(?![A-Za-z])(?! f)", body))
    count += len(re.findall(rb"(?<![-\d.])(-?[\d.]+)\s+(-?[\d.]+)\s+m\s+\1\s+\2\s+l(?![A-Za-z])", body))
print(count)
