#!/usr/bin/python3
"""Counts the closed subpaths (the dots: Cairo closes each circle with `h`) in a PDF's content
streams, after inflating them. Prints the count."""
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
print(count)
