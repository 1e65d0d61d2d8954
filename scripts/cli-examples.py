#!/usr/bin/env python3
"""The examples of docs/cli.md are the program's own output.

Every fenced block of docs/cli.md whose first line starts with `$ ` is a shell session: each
`$ ` line is a command, the lines after it (to the next `$ ` line or the block's end) its
output. This script runs each block as one bash script (so `echo $?` sees the command before
it), with the `tensioner` binary given on PATH, in a scratch folder that has a `docs/img/` for
the plots the examples write and the repository's `data/` (linked); a command of the form
`... --params NAME.json  # CONTENT` gets NAME.json with CONTENT first.

usage: scripts/cli-examples.py --write|--check [--tensioner PATH]
  --write   replace the outputs in docs/cli.md with what the program prints now, and the
            figures the examples draw in docs/img/
  --check   exit 1 (with a diff) when docs/cli.md differs from the program's output; wall
            times ("0.8 ms", "in 0.03 s") are masked, since they differ from run to run

Needs bash and, for the `jq` example, jq.
"""

import argparse
import difflib
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "cli.md"
FENCE = re.compile(r"^```([^\n`]*)\n(.*?)^```\n", re.S | re.M)
MARK = "@@cli-example-command@@"
# Wall times and the durations that depend on the machine's load.
TIMES = [
    (re.compile(r"\b\d+(\.\d+)? ms\b"), "<t> ms"),
    (re.compile(r"\bin \d+(\.\d+)? s\b"), "in <t> s"),
]


def sessions(text):
    """(start, end, commands) of every shell-session block: commands as (line, output)."""
    for m in FENCE.finditer(text):
        lang, body = m.group(1).strip(), m.group(2)
        if lang or not body.startswith("$ "):
            continue
        commands = []
        for line in body.splitlines():
            if line.startswith("$ "):
                commands.append([line, []])
            else:
                commands[-1][1].append(line)
        yield m.start(2), m.end(2), commands


def run_session(commands, tensioner, scratch):
    """The outputs of one session's commands, run as one script in `scratch`."""
    # Each command in braces with its own line, so that a trailing `# comment` cannot swallow
    # the redirection; `$?` is restored after the marker so that `echo $?` sees the command
    # before it, not the marker's echo.
    script = ["set +e", "status=0"]
    for line, _ in commands:
        cmd = line[2:]
        files = re.search(r"--params\s+(\S+\.json)\s+#\s*(\{.*\})\s*$", cmd)
        if files:
            (scratch / files.group(1)).write_text(files.group(2) + "\n")
        script.append(f"echo {MARK}; (exit $status)")
        script.append(f"{{ {cmd}\n}} 2>&1; status=$?")
    env = dict(os.environ, PATH=f"{Path(tensioner).resolve().parent}:{os.environ['PATH']}")
    done = subprocess.run(["bash", "-c", "\n".join(script)], cwd=scratch, env=env,
                          capture_output=True, text=True, timeout=600)
    parts = done.stdout.split(MARK + "\n")[1:]
    if len(parts) != len(commands):
        sys.exit(f"cli-examples: expected {len(commands)} outputs, got {len(parts)}:\n"
                 f"{done.stdout}{done.stderr}")
    return [p.rstrip("\n").splitlines() for p in parts]


def regenerate(text, tensioner, images_to=None):
    """docs/cli.md with every session's output as the program prints it now; the plots the
    examples write are copied to `images_to` when given."""
    out, last = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        (scratch / "docs" / "img").mkdir(parents=True)
        # The repository's data files (example records), read-only by convention.
        (scratch / "data").symlink_to(ROOT / "data")
        for start, end, commands in sessions(text):
            outputs = run_session(commands, tensioner, scratch)
            body = "".join(line + "\n" + "".join(o + "\n" for o in output)
                           for (line, _), output in zip(commands, outputs))
            out.append(text[last:start])
            out.append(body)
            last = end
        if images_to is not None:
            for image in sorted((scratch / "docs" / "img").iterdir()):
                (images_to / image.name).write_bytes(image.read_bytes())
    out.append(text[last:])
    return "".join(out)


def masked(text):
    for pattern, repl in TIMES:
        text = pattern.sub(repl, text)
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", action="store_true")
    mode.add_argument("--check", action="store_true")
    ap.add_argument("--tensioner", default=str(ROOT / "target" / "release" / "tensioner"))
    a = ap.parse_args()
    if not Path(a.tensioner).is_file():
        sys.exit(f"cli-examples: {a.tensioner} not found (cargo build --release -p tensioner-cli)")
    text = DOC.read_text()
    new = regenerate(text, a.tensioner, ROOT / "docs" / "img" if a.write else None)
    if a.write:
        DOC.write_text(new)
        print(f"wrote {DOC.relative_to(ROOT)}")
        return
    old_m, new_m = masked(text), masked(new)
    if old_m != new_m:
        sys.stdout.writelines(difflib.unified_diff(
            old_m.splitlines(True), new_m.splitlines(True), "docs/cli.md", "program output"))
        sys.exit("cli-examples: docs/cli.md is not the program's output: "
                 "run scripts/cli-examples.py --write and commit it")
    print("docs/cli.md: every example is the program's output")


if __name__ == "__main__":
    main()
