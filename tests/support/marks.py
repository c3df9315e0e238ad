#!/usr/bin/env python3
"""marks.py MARKED PLAIN [LEFT [STEPS]]: the singular-point marks (core/singular_marks.h) one picture
adds to the same picture without them, right of column LEFT (0): the connected sets of pixels
where a channel moved by more than 40 steps. Prints "marks N discs D rings R": a disc's centre
is red (a node in front), a ring's keeps the plain picture's colour within STEPS (0; a node the
surface hides)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pixels import pixels_of  # noqa: E402

w, h, marked = pixels_of(sys.argv[1])
_, _, plain = pixels_of(sys.argv[2])
left = int(sys.argv[3]) if len(sys.argv) > 3 else 0
steps = int(sys.argv[4]) if len(sys.argv) > 4 else 0
ink = {(i % w, i // w) for i, (p, q) in enumerate(zip(marked, plain))
       if i % w >= left and any(abs(p[c] - q[c]) > 40 for c in range(3))}
marks = []
while ink:  # 8-neighbours
    stack, group = [ink.pop()], []
    while stack:
        x, y = stack.pop()
        group.append((x, y))
        for n in [(x + dx, y + dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]:
            if n in ink:
                ink.remove(n)
                stack.append(n)
    marks.append(group)
discs = rings = 0
for group in marks:
    cx = round(sum(x for x, _ in group) / len(group))
    cy = round(sum(y for _, y in group) / len(group))
    r, g, b = marked[cy * w + cx]
    if r > 200 and g < 80 and b < 80:
        discs += 1
    elif all(abs(marked[cy * w + cx][c] - plain[cy * w + cx][c]) <= steps for c in range(3)):
        rings += 1
print("marks %d discs %d rings %d" % (len(marks), discs, rings))
