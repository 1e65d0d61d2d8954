#!/usr/bin/env python3
"""Reads valgrind memcheck's XML output (--xml=yes) of a Python process that loaded the FMU
and fails only on what belongs to the FMU's library (scripts/valgrind-fmpy.sh runs it).

usage: scripts/valgrind-fmpy.py [--lib HydraulicTensioner.so] MEMCHECK.xml...
exit:  0 nothing of ours, 1 errors or leaks of ours (printed with their stacks),
       2 unusable input (no file, not valgrind XML, valgrind did not finish)

In scope ("ours"), counted and printed with every stack:
  - every error that is not a leak (InvalidRead/Write, UninitValue/Condition, InvalidFree,
    MismatchedFree, Overlap, SyscallParam, ...) that one of its stacks attributes to the
    library: the stack where it happened, or an auxiliary one (where the block was allocated
    or freed, where the uninitialised value was created);
  - definitely and indirectly lost blocks (Leak_DefinitelyLost, Leak_IndirectlyLost) whose
    allocation stack is attributed to the library.
A stack is attributed to the library when, walking from the innermost frame outwards, past
the system code in between (valgrind's malloc replacement, libc, ld.so, libffi, fmpy's
logger proxy, frames without an object), the first frame that is either in the library or in
Python (the interpreter, libpython, any *.cpython-*.so / *.abi3.so extension module) is in
the library. So an error inside a callback of ours into Python (the FMI logger) is Python's,
and a block Python allocates there is Python's too; a memcpy or strlen of ours, or a bad
argument we pass through fmpy's C logger proxy to vsnprintf, is ours.

Out of scope and only counted: CPython's own reports (with PYTHONMALLOC=malloc the
interpreter shows uninitialised-value uses in its small-int and frame code, ld.so's strncmp
reads past a block while resolving $ORIGIN rpaths, and the objects it never frees at exit are
"definitely lost"), and possibly-lost / still-reachable blocks of anyone.
"""

import argparse
import collections
import os
import re
import sys
import xml.etree.ElementTree as ET

LEAKS_OF_INTEREST = {"Leak_DefinitelyLost", "Leak_IndirectlyLost"}
# Python's side: the interpreter and its extension modules (numpy, lxml, _ctypes, ...).
PYTHON_OBJ = re.compile(r"^(python[0-9.]*|libpython.*\.so.*|.*\.cpython-.*\.so|.*\.abi3\.so)$")


def frames(stack):
    """(function, object basename, file:line or '') of each frame, innermost first."""
    for f in stack.iter("frame"):
        where = f.findtext("file")
        if where and f.findtext("line"):
            where += ":" + f.findtext("line")
        yield (f.findtext("fn") or f.findtext("ip") or "???",
               os.path.basename(f.findtext("obj") or ""), where or "")


def attributed_to(stack, lib):
    """True when the first frame, from the innermost, that is in `lib` or in Python is in
    `lib` (see the module docs)."""
    for _, obj, _ in frames(stack):
        if obj == lib:
            return True
        if PYTHON_OBJ.match(obj):
            return False
    return False


def load(path):
    """The <valgrindoutput> root of one XML file, or an error message."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        return None, f"{path}: not readable as XML ({e})"
    if root.tag != "valgrindoutput" or root.findtext("tool") != "memcheck":
        return None, f"{path}: not memcheck's XML output"
    # <status> is written twice: RUNNING at the start, FINISHED when the process exits.
    if "FINISHED" not in [s.findtext("state") for s in root.iter("status")]:
        return None, f"{path}: valgrind did not finish (the process crashed or was killed?)"
    return root, None


def stack_lines(stack, indent):
    """The frames of a stack up to the first one in Python (the rest is the interpreter)."""
    lines, rest = [], list(frames(stack))
    while rest:
        fn, obj, where = rest.pop(0)
        lines.append(f"{indent}{fn}  ({obj}{' ' + where if where else ''})")
        if PYTHON_OBJ.match(obj):
            break
    if rest:
        lines.append(f"{indent}... {len(rest)} more frames in Python")
    return lines


def describe(error):
    what = error.findtext("what") or error.findtext("xwhat/text") or ""
    lines = [f"{error.findtext('kind')}: {what}"]
    # Stacks and the auxiliary descriptions come in document order: stack, auxwhat, stack...
    for child in error:
        if child.tag == "auxwhat":
            lines.append(f"  {child.text}")
        elif child.tag == "xauxwhat":
            lines.append(f"  {child.findtext('text')}")
        elif child.tag == "origin":
            lines.append(f"  {child.findtext('what')}")
            lines += stack_lines(child.find("stack"), "      ")
        elif child.tag == "stack":
            lines += stack_lines(child, "    ")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lib", default="HydraulicTensioner.so",
                        help="basename of the library in scope (default: %(default)s)")
    parser.add_argument("xml", nargs="+")
    args = parser.parse_args()

    ours, others = [], collections.Counter()
    for path in args.xml:
        root, problem = load(path)
        if problem:
            print(f"valgrind-fmpy: {problem}", file=sys.stderr)
            return 2
        for error in root.iter("error"):
            kind = error.findtext("kind")
            if kind.startswith("Leak_") and kind not in LEAKS_OF_INTEREST:
                others[kind] += 1  # possibly lost, still reachable: nobody's failure
                continue
            # The stacks of an error: its own, the auxiliary ones (allocated/freed at) and
            # the origin of an uninitialised value (--track-origins=yes).
            if any(attributed_to(s, args.lib) for s in error.iter("stack")):
                ours.append(error)
            else:
                others[kind] += 1

    summary = ", ".join(f"{n} {k}" for k, n in sorted(others.items())) or "none"
    print(f"valgrind-fmpy: out of scope (not {args.lib}'s): {summary}")
    if not ours:
        print(f"valgrind-fmpy: {args.lib}: no invalid access, uninitialised value, bad free "
              "or definite/indirect leak")
        return 0
    shown = 5  # the first ones in full; a leak in a loop is reported once per loss record
    for error in ours[:shown]:
        print("\n" + describe(error))
    if len(ours) > shown:
        print(f"\n... and {len(ours) - shown} more (all in the XML log)")
    print(f"\nvalgrind-fmpy: {args.lib}: FAILED: {len(ours)} error(s) or leak(s) of ours "
          f"({', '.join(sorted({e.findtext('kind') for e in ours}))})")
    return 1


if __name__ == "__main__":
    sys.exit(main())
