"""--replay DIR: runs the committed reproducers listed in DIR/cases.json (tests/fuzz_cases/) with the
fuzzer's checks, or the exit codes an entry expects; prints one line per reproducer."""
import json
import os
import re
import shutil
import signal

from .case import Case
from .checks import first_line


def setup_input(c, replay_dir, in_dir):
    """Puts the entry's input into in_dir (a copy, or what its "setup" makes); returns (path, size)."""
    inp = os.path.join(in_dir, c["input"])
    setup = c.get("setup", "")
    src = os.path.join(replay_dir, c["input"])
    if os.path.isdir(src):
        shutil.copytree(src, inp)
    elif os.path.isfile(src):
        shutil.copy(src, inp)
    if setup == "dir":
        os.makedirs(inp)
    elif setup == "fifo":
        os.mkfifo(inp)
    elif setup.startswith("fifo:"):
        os.mkfifo(os.path.join(in_dir, setup[5:]))
    elif setup.startswith("symlink:"):
        parts = setup.split(":")
        os.symlink(parts[1], os.path.join(in_dir, parts[2]) if len(parts) > 2 else inp)
    return inp, os.path.getsize(src) if os.path.isfile(src) else 0


def replay_one(c, opts):
    """Runs one reproducer; returns its Case (failures filled in) and the Run."""
    case = Case(0, opts, [])
    case.dir = os.path.join(opts.work, "replay_" + c["name"])
    case.in_dir = os.path.join(case.dir, "in")
    shutil.rmtree(case.dir, ignore_errors=True)
    os.makedirs(case.in_dir)
    inp, case.input_size = setup_input(c, opts.replay, case.in_dir)
    case.input_path = inp
    out = os.path.join(case.dir, "out")
    argv = [opts.volskin] + [a.replace("{input}", inp).replace("{out}", out) for a in c["args"]]
    r = case.run(argv, "run")
    if "expect" in c:
        if r.timed_out or r.signal is not None:
            case.check_run(r)
        elif r.code not in c["expect"]:
            case.fail("exit-%s" % r.code, "expected %s: %s" % (c["expect"], first_line(
                (r.stderr + r.stdout).decode("utf-8", "replace"))))
    else:
        case.check_run(r, out if c["args"][0] == "bake" else None)
    return case, r


def replay(opts):
    """Runs the reproducers of a cases.json (tests/fuzz_cases/) with the same checks; 1 when any fails."""
    with open(os.path.join(opts.replay, "cases.json")) as f:
        cases = json.load(f)
    if opts.match:
        cases = [c for c in cases if re.search(opts.match, c["name"])]
    failed = 0
    for c in cases:
        case, r = replay_one(c, opts)
        status = "FAIL" if case.failures else "ok"
        failed += bool(case.failures)
        result = ("signal %s" % signal.Signals(r.signal).name if r.signal else "timeout" if r.timed_out
                  else "exit %s" % r.code)
        print("%-28s %-4s %s, %.1f s, %d MB  %s" % (c["name"], status, result, r.seconds, r.rss_kb // 1024,
                                                 "; ".join("%s: %s" % f for f in case.failures)[:300]))
        if not opts.keep:
            shutil.rmtree(case.dir, ignore_errors=True)
    print("%d of %d reproducers fail" % (failed, len(cases)))
    return 1 if failed else 0
