#!/usr/bin/env python3
"""config/dds/loopback-fleet.xml is config/dds/loopback.xml with 4 MiB socket buffers and its own
header, nothing else: any other difference (loopback.xml changed and the fleet file not, or the
other way) fails, naming the first differing line. Usage: check_fleet_profile.py [SOURCE_DIR]."""
import sys
from pathlib import Path

root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent
base = (root / "config/dds/loopback.xml").read_text().splitlines()
fleet = (root / "config/dds/loopback-fleet.xml").read_text().splitlines()
BUFFERS = ["        <sendBufferSize>4194304</sendBufferSize>",
           "        <receiveBufferSize>4194304</receiveBufferSize>"]
MARK = "  What follows is loopback.xml's own text:"

if MARK not in fleet or not all(b in fleet for b in BUFFERS):
    sys.exit("loopback-fleet.xml: its header mark or its two buffer lines are missing")
start = fleet.index(MARK)
# The fleet file without its own header lines (between "<!--" and the mark) and the buffers.
rest = fleet[:2] + fleet[start + 1:]
rest = [line for line in rest if line not in BUFFERS]
for i, (a, b) in enumerate(zip(base, rest)):
    if a != b:
        sys.exit(f"loopback-fleet.xml differs from loopback.xml at loopback.xml line {i + 1}:\n"
                 f"  loopback.xml:       {a}\n  loopback-fleet.xml: {b}\n"
                 "make the fleet file loopback.xml plus the two buffer lines again")
if len(base) != len(rest):
    sys.exit(f"loopback-fleet.xml has {len(rest)} lines of loopback.xml's text, loopback.xml "
             f"{len(base)}")
print(f"loopback-fleet.xml = loopback.xml ({len(base)} lines) + 4 MiB socket buffers")
