#!/usr/bin/python3
"""Counts the dots in a PDF's content streams, after inflating them, and prints the count. A dot
is a closed subpath (Cairo closes each filled circle or square with `h`) or a zero-length
subpath `x y m x y l`, which a stroke with round caps paints as a disk."""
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
    count += len(re.findall(rb"(?<![-\d.])(-?[\d.]+)\s+(-?[\d.]+)\s+m\s+\1\s+\2\s+l(?![A-Za-z])", body))
print(count)
