"""The command line: options, the seed characters, the reference bakes of the diff cases, the
driver that runs cases on a thread pool, and the summary (summary.txt, summary.json)."""
import argparse
import concurrent.futures
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

from . import ROOT
from .case import Case
from .failures import save_failure, signature, what_was_done
from .gltf_doc import Doc
from .replay import replay

CASE_KINDS = ["mutation", "signal", "concurrent", "write_failure", "resource", "diff", "farm"]


def parse_args(description, argv=None):
    ap = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", type=int, default=300, help="cases to run (default 300)")
    ap.add_argument("--seconds", type=float, default=0, help="stop starting cases after S seconds")
    ap.add_argument("--seed", default="1", help="RNG seed (a case is a function of seed and index)")
    ap.add_argument("--first", type=int, default=0, help="index of the first case (default 0)")
    ap.add_argument("--case", type=int, action="append", help="run only this case index (repeatable)")
    ap.add_argument("--only", choices=CASE_KINDS, help="draw only this kind of case")
    ap.add_argument("--volskin", default=os.path.join(ROOT, "build", "bin", "volskin"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per command (default 20)")
    ap.add_argument("--mem-mb", type=int, default=4096, help="RLIMIT_AS of each command (default 4096)")
    ap.add_argument("--max-rss-mb", type=int, default=1024,
                    help="peak RSS above which a small input (< 1 MiB) is a 'memory' failure (default 1024)")
    ap.add_argument("--max-seconds", type=float, default=10.0,
                    help="seconds above which a small input is a 'slow' failure (default 10)")
    ap.add_argument("--max-message", type=int, default=400, help="longest error message accepted, bytes")
    ap.add_argument("--handler-grace", type=float, default=0.2,
                    help="a signal sent this soon after the start, before the process installed its handler, may kill "
                         "it (the dynamic loader runs first); later it is a failure (default 0.2 s)")
    ap.add_argument("--big-file-mb", type=int, default=1100, help="size of the (sparse) huge-file case")
    ap.add_argument("--no-diff", action="store_true", help="no volskin diff cases")
    ap.add_argument("--replay", metavar="DIR", help="run the reproducers listed in DIR/cases.json instead of fuzzing")
    ap.add_argument("--match", metavar="REGEX", help="with --replay: only the reproducers whose name matches")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "fuzz_mutate"))
    ap.add_argument("--keep", action="store_true", help="keep every case folder (default: only failures are saved)")
    ap.add_argument("--keep-per-class", type=int, default=5, help="reproducers saved per failure class")
    return ap.parse_args(argv)


def find_seeds():
    """testdata/*.gltf|glb, testdata/features/*.gltf and ../shared/assets/*/glTF*/, those that load."""
    pats = [("testdata", (".gltf", ".glb")), ("testdata/features", (".gltf",))]
    seeds = []
    for d, exts in pats:
        p = os.path.join(ROOT, d)
        if os.path.isdir(p):
            seeds += [os.path.join(p, f) for f in sorted(os.listdir(p)) if f.endswith(exts)]
    assets = os.path.normpath(os.path.join(ROOT, "..", "shared", "assets"))
    if os.path.isdir(assets):
        for model in sorted(os.listdir(assets)):
            md = os.path.join(assets, model)
            if not os.path.isdir(md):
                continue
            for sub in sorted(os.listdir(md)):
                sd = os.path.join(md, sub)
                if sub.startswith("glTF") and os.path.isdir(sd):
                    seeds += [os.path.join(sd, f) for f in sorted(os.listdir(sd)) if f.endswith((".gltf", ".glb"))]
    ok = []
    for s in seeds:
        try:
            Doc(s)
            ok.append(s)
        except (ValueError, OSError) as e:
            print("skipping seed %s: %s" % (s, e), file=sys.stderr)
    return ok


def make_diff_base(opts):
    """Two small reference bakes of elbow.gltf (OBJ and glb) for the diff cases."""
    elbow = os.path.join(ROOT, "testdata", "elbow.gltf")
    if not os.path.isfile(elbow):
        return None
    base = {}
    for fmt in ("obj", "glb"):
        d = os.path.join(opts.work, "diff_base_" + fmt)
        shutil.rmtree(d, ignore_errors=True)
        r = subprocess.run([opts.volskin, "bake", elbow, "-o", d, "--format", fmt, "--fps", "4", "-q"],
                           capture_output=True, timeout=120)
        if r.returncode != 0:
            print("diff cases disabled: the reference bake failed: %s" % r.stderr.decode()[:300], file=sys.stderr)
            return None
        base[fmt] = d
    return base


class Tally:
    """What the finished cases did: kinds, command results, failure classes and signatures."""

    def __init__(self, opts):
        self.opts = opts
        self.start = time.monotonic()
        self.stats = {"cases": 0, "kinds": {}, "exit": {}, "failing_cases": 0}
        self.classes, self.sigs, self.counts = {}, {}, {}
        self.lock = threading.Lock()

    def done(self, case):
        stats, opts = self.stats, self.opts
        with self.lock:
            stats["cases"] += 1
            stats["kinds"][case.kind] = stats["kinds"].get(case.kind, 0) + 1
            for tag, r in case.runs:
                key = "%s %s" % (tag.rstrip("01"), ("signal " + signal.Signals(r.signal).name) if r.signal
                                 else "timeout" if r.timed_out else "exit %s" % r.code)
                stats["exit"][key] = stats["exit"].get(key, 0) + 1
            if case.failures:
                stats["failing_cases"] += 1
                save_failure(case, opts, self.counts)
                for cls, detail in case.failures:
                    self.classes.setdefault(cls, []).append(case.index)
                    s = signature(cls, detail)
                    if cls in ("timeout", "memory", "slow", "signal"):
                        s += " {%s}" % what_was_done(case)
                    self.sigs.setdefault(s, [0, case.index, detail, case.notes])
                    self.sigs[s][0] += 1
            if not opts.keep:
                shutil.rmtree(case.dir, ignore_errors=True)
            if stats["cases"] % 50 == 0:
                print("  %d cases, %d failing, %.0f s" % (stats["cases"], stats["failing_cases"],
                                                          time.monotonic() - self.start), flush=True)

    def summary(self):
        stats = self.stats
        elapsed = time.monotonic() - self.start
        lines = ["", "fuzz_mutate summary: seed %r, %d cases in %.0f s, %d failing"
                 % (self.opts.seed, stats["cases"], elapsed, stats["failing_cases"]), "",
                 "case kinds: " + ", ".join("%s %d" % kv for kv in sorted(stats["kinds"].items())), "",
                 "%-40s %7s" % ("command result", "count")]
        lines += ["%-40s %7d" % kv for kv in sorted(stats["exit"].items())]
        lines += ["", "%-28s %7s  %s" % ("failure class", "cases", "first cases")]
        lines += ["%-28s %7d  %s" % (c, len(v), " ".join(map(str, v[:6]))) for c, v in sorted(self.classes.items())]
        lines += ["", "distinct failures (class: message pattern) -- count, first case, detail:"]
        for s, (n, first, detail, notes) in sorted(self.sigs.items()):
            lines.append("  [%d] %s" % (n, s))
            lines.append("        case %d: %s | %s" % (first, detail[:200], "; ".join(notes)[:300]))
        if self.classes:
            lines.append("\nreproducers: %s" % os.path.join(self.opts.out, "failures"))
        return "\n".join(lines) + "\n"

    def write(self):
        text = self.summary()
        print(text)
        with open(os.path.join(self.opts.out, "summary.txt"), "w") as f:
            f.write(text)
        with open(os.path.join(self.opts.out, "summary.json"), "w") as f:
            json.dump({"seed": self.opts.seed, "stats": self.stats, "classes": self.classes,
                       "signatures": {s: {"count": v[0], "first_case": v[1], "detail": v[2], "notes": v[3]}
                                      for s, v in self.sigs.items()}}, f, indent=1)


def run_cases(opts, seeds, indices, tally):
    """Runs the cases on opts.jobs threads, at most 2 * jobs queued, none started after opts.seconds."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, opts.jobs)) as pool:
        pending = set()
        it = iter(indices)
        while True:
            while len(pending) < 2 * max(1, opts.jobs):
                if opts.seconds and time.monotonic() - tally.start > opts.seconds:
                    break
                i = next(it, None)
                if i is None:
                    break
                pending.add(pool.submit(Case(i, opts, seeds).execute))
            if not pending:
                break
            finished, pending = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for f in finished:
                tally.done(f.result())


def main(description=None, argv=None):
    opts = parse_args(description, argv)
    # A shell starts background jobs with SIGINT ignored, and an ignored signal stays ignored across
    # exec: volskin would then survive a SIGINT during loading. A handled signal is reset by exec.
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    opts.volskin = os.path.abspath(opts.volskin)
    if not os.access(opts.volskin, os.X_OK):
        print("fuzz_mutate: no volskin at %s (build it or pass --volskin)" % opts.volskin, file=sys.stderr)
        return 2
    opts.out = os.path.abspath(opts.out)
    opts.work = os.path.join(opts.out, "work")
    os.makedirs(opts.work, exist_ok=True)
    if opts.replay:
        return replay(opts)
    seeds = find_seeds()
    if not seeds:
        print("fuzz_mutate: no seed files", file=sys.stderr)
        return 2
    opts.diff_base = None if opts.no_diff else make_diff_base(opts)
    indices = opts.case if opts.case else range(opts.first, opts.first + opts.cases)
    print("fuzz_mutate: %d seeds, seed %r, %s cases, %d jobs, volskin %s"
          % (len(seeds), opts.seed, len(indices), opts.jobs, opts.volskin), flush=True)
    tally = Tally(opts)
    run_cases(opts, seeds, indices, tally)
    tally.write()
    return 1 if tally.classes else 0
