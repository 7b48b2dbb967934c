#!/usr/bin/python3
"""docs/errors.md is true: every bad input it lists, run through the real CLI.

docs/errors.md holds tables whose rows read

    | what is wrong | `gnp COMMAND ...` | EXIT | `MESSAGE` |

This script runs each row's command from the source tree's root, with $T a
scratch directory that it fills first with the fixtures listed in FIXTURES
(and rendered into the document's fixture table), and compares the exit
status and the standard error (one line; $T and the tree's path written
back as "$T" and nothing) with the row.

    errors_catalogue.py --check   (make test) a row that differs fails, with
                                  a diff of the rows
    errors_catalogue.py --write   rewrites the EXIT and MESSAGE columns and
                                  the fixture table from what gnp says now

A new kind of bad input is a new row: write its first two columns, run
--write, read what it says, commit.
"""
import argparse
import difflib
import fcntl
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "errors.md")
ROW = re.compile(r"^\| (?P<kind>[^|]*?) \| `(?P<cmd>gnp[^`]*)` \| (?P<exit>[^|]*?) \| (?P<msg>.*) \|$")
FIX_BEGIN = "<!-- fixtures: begin (tests/errors_catalogue.py --write) -->"
FIX_END = "<!-- fixtures: end -->"

WF = os.path.join(ROOT, "genomes", "wall_follower.json")

# name -> (what it is, how to make it: text for a file, or a function of T)
def _fifo(path):
    os.mkfifo(path)


def _dir(path):
    os.mkdir(path)


def _copy_wf(path):
    shutil.copyfile(WF, path)


def _tiny_run(path):
    subprocess.run([GNP, "train", "--preset", "tiny", "--run", path, "--generations", "2", "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)


def _run_copy_with(edit):
    def make(path):
        shutil.copytree(os.path.join(T, "run"), path)
        edit(path)
    return make


def _truncate_checkpoint(path):
    ck = os.path.join(path, "checkpoint.bin")
    with open(ck, "rb") as f:
        data = f.read()
    with open(ck, "wb") as f:
        f.write(data[: len(data) // 2])


def _edit_derived(path):
    cfg = os.path.join(path, "config.ini")
    with open(cfg) as f:
        text = f.read()
    head, derived = text.split("\n[derived]\n")
    derived, n = re.subn(r"(?m)^(mutation\s*=\s*)7$", r"\g<1>8", derived, count=1)
    assert n == 1, cfg
    text = head + "\n[derived]\n" + derived
    with open(cfg, "w") as f:
        f.write(text)


def _trace(path):
    subprocess.run([GNP, "record", "-g", WF, "--synthetic", "-n", "20", "-o", path], check=True,
                   stdout=subprocess.DEVNULL)


def _truncate_trace(path):
    _trace(path)
    with open(path, "rb") as f:
        data = f.read()
    with open(path, "wb") as f:
        f.write(data[:-7])



FIXTURES = [
    ("fifo", "a FIFO (named pipe)", _fifo),
    ("dir", "an empty directory", _dir),
    ("self.json", "a copy of genomes/wall_follower.json", _copy_wf),
    ("run", "a finished 2-generation run of the tiny preset", _tiny_run),
    ("locked", "a copy of $T/run that another process holds locked (flock), as a running "
               "`gnp train` does", _run_copy_with(lambda p: None)),
    ("badck", "a copy of $T/run whose checkpoint.bin was cut in half", _run_copy_with(_truncate_checkpoint)),
    ("derived", "a copy of $T/run whose config.ini [derived] mutation was edited (7 -> 8)",
     _run_copy_with(_edit_derived)),
    ("wf.trace", "a 20-step trace of the wall follower (gnp record --synthetic)", _trace),
    ("short.trace", "a 20-step trace (gnp record --synthetic) without its last 7 bytes", _truncate_trace),
    ("dup.ini", "a configuration that sets [ga] population twice", "[ga]\npopulation = 40\npopulation = 50\n"),
    ("nul.ini", "a configuration with a NUL byte in a line", "[ga]\npopulation = 40\x00 junk\n"),
    ("unclosed.ini", "a configuration whose section header lacks its ]", "[ga\npopulation = 40\n"),
    ("unknown.ini", "a configuration with a misspelt key", "[ga]\npopulaton = 40\n"),
    ("range.ini", "a configuration with a probability above 1", "[ga]\npm = 2\n"),
    ("noarena.ini", "a configuration whose arena file does not exist", "[episode]\narena = nowhere.arena\n"),
    ("text.txt", "a text file that is not JSON, an arena or a trace", "hello\n"),
]

GNP = None
T = None


def make_fixtures():
    for name, _, how in FIXTURES:
        path = os.path.join(T, name)
        if callable(how):
            how(path)
        else:
            with open(path, "w") as f:
                f.write(how)


def fixture_table():
    lines = [FIX_BEGIN, "", "| `$T/...` | what it is |", "|---|---|"]
    for name, what, _ in FIXTURES:
        lines.append("| `$T/%s` | %s |" % (name, what))
    lines += ["", FIX_END]
    return lines


def run_row(cmd):
    """(exit status, standard error as one documented line) of a row's command."""
    argv = shlex.split(cmd)
    assert argv[0] == "gnp", cmd
    env = dict(os.environ)
    env.pop("GNP_DATA_DIR", None)
    argv = [GNP] + [os.path.expandvars(a) if "$T" in a else a for a in argv[1:]]
    p = subprocess.run(argv, cwd=ROOT, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, timeout=60)
    err = p.stderr.decode("utf-8", "backslashreplace").rstrip("\n")
    err = err.replace(T, "$T").replace(ROOT + "/", "")
    return p.returncode, " ⏎ ".join(err.split("\n"))


def md_escape(msg):
    return msg.replace("|", "\\|")


def main():
    global GNP, T
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="fail if docs/errors.md differs from the CLI")
    mode.add_argument("--write", action="store_true", help="rewrite the exit and message columns")
    ap.add_argument("--gnp", default=os.path.join(ROOT, "build", "gnp"), help="the gnp program")
    args = ap.parse_args()
    GNP = os.path.abspath(args.gnp)
    if not os.access(GNP, os.X_OK):
        sys.exit("errors_catalogue: %s is not an executable (make build/gnp)" % GNP)
    with open(DOC) as f:
        doc = f.read().split("\n")
    T = tempfile.mkdtemp(prefix="gnp-errors-")
    os.environ["T"] = T  # for the commands' $T (os.path.expandvars)
    try:
        make_fixtures()
        lock = os.open(os.path.join(T, "locked"), os.O_RDONLY | os.O_DIRECTORY)
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        out, rows = [], 0
        skip = False
        for line in doc:
            if line == FIX_BEGIN:
                out += fixture_table()
                skip = True
                continue
            if skip:
                skip = line != FIX_END
                continue
            m = ROW.match(line)
            if m is None:
                out.append(line)
                continue
            rows += 1
            code, msg = run_row(m.group("cmd"))
            out.append("| %s | `%s` | %d | `%s` |" % (m.group("kind"), m.group("cmd"), code, md_escape(msg)))
        os.close(lock)
    finally:
        shutil.rmtree(T, ignore_errors=True)
    if rows == 0:
        sys.exit("errors_catalogue: no rows found in %s" % DOC)
    if args.write:
        with open(DOC, "w") as f:
            f.write("\n".join(out))
        print("errors_catalogue: %d rows written to docs/errors.md" % rows)
        return 0
    diff = list(difflib.unified_diff(doc, out, "docs/errors.md", "what gnp says now", lineterm="", n=0))
    if diff:
        print("\n".join(diff))
        print("errors_catalogue: docs/errors.md differs from the CLI in %d line(s); "
              "fix the CLI or run tests/errors_catalogue.py --write and read the diff"
              % sum(1 for d in diff if d.startswith("-") and not d.startswith("---")))
        return 1
    print("errors_catalogue: %d bad inputs, each with its documented exit status and message" % rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
