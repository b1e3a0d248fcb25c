"""One fuzz case: a pure function of (--seed, case index). Case draws its kind, builds its inputs,
runs volskin and records failures as (class, detail). The checks every run must pass live here
(check_run); the kinds of case are mixins: bake_cases (mutation, signal, concurrent, write failure,
resource), farm_cases (plan manifests, chunk files, VAT folders), diff_cases (volskin diff)."""
import os
import random
import shutil
import signal
import traceback

from . import ROOT
from .bake_cases import BakeCases
from .checks import check_csv, check_frames, check_glb, first_line, gap_after_prefix, list_output
from .diff_cases import DiffCases
from .farm_cases import FarmCases
from .gltf_doc import Doc, accessor_uses, read_floats
from .runner import run_cmd

SMALL_INPUT = 1 << 20  # inputs below this size must not take gigabytes or many seconds
# The same draw whatever the options, so that --case I replays case I of a full run.
KINDS = [("mutation", 70), ("signal", 8), ("concurrent", 2), ("write_failure", 4), ("resource", 3),
         ("diff", 11), ("farm", 8)]


class CaseBase:
    """A case's folder, rng, inputs and runs, and the checks every run must pass."""

    def __init__(self, index, opts, seeds):
        self.index, self.opts, self.seeds = index, opts, seeds
        self.rng = random.Random("%s:%d" % (opts.seed, index))
        self.dir = os.path.join(opts.work, "case_%06d" % index)
        self.in_dir = os.path.join(self.dir, "in")
        self.kind = ""
        self.notes = []
        self.runs = []
        self.failures = []   # (class, detail)
        self.input_path = None
        self.input_size = 0

    def fail(self, cls, detail):
        self.failures.append((cls, detail))

    def seed_note(self, doc):
        return "seed " + os.path.relpath(doc.seed_path, ROOT)

    # -- inputs
    def write_doc(self, doc, name=None):
        """Writes doc (and its side files and special files) into the input folder; returns its path."""
        os.makedirs(self.in_dir, exist_ok=True)
        data = doc.serialise()
        name = name or ("m_" + doc.name)
        path = os.path.join(self.in_dir, name)
        for rel, content in doc.side.items():
            p = os.path.join(self.in_dir, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "wb") as f:
                f.write(content)
        for rel, what in doc.special:
            p = os.path.join(self.in_dir, rel)
            if os.path.lexists(p):
                continue
            if what == "dir":
                os.makedirs(p)
            elif what == "fifo":
                os.mkfifo(p)
            elif what.startswith("symlink:"):
                os.symlink(what[8:], p)
        with open(path, "wb") as f:
            f.write(data)
        self.input_path = path
        self.input_size = len(data) + sum(len(c) for c in doc.side.values())
        return path

    def pick_seed(self, small=False):
        seeds = [s for s in self.seeds if not small or os.path.getsize(s) < 40000] or self.seeds
        return self.rng.choice(seeds)

    def pick_animated(self, small=True):
        for _ in range(20):
            s = self.pick_seed(small=small)
            d = Doc(s)
            if d.json.get("animations") and any(read_floats(d, ai) for ai in accessor_uses(d).get("time", [])):
                return s
        return self.pick_seed()

    def bake_args(self, inp, out, fmt, extra=None, fps=None):
        """A bake command line with randomly drawn options (the draws depend only on the case's rng)."""
        r = self.rng
        a = [self.opts.volskin, "bake", inp, "-o", out, "--format", fmt]
        extra = list(extra or [])
        if r.random() < 0.25:
            a += ["--oracle", "off"]
        x = r.random()
        if x < 0.2:
            a += ["--correction", "normal"]
        elif x < 0.3:
            a += ["--correction", "none"]
        if "--threads" in extra:
            pass
        elif r.random() < 0.25:
            a += ["--threads", "2"]
        elif r.random() < 0.3:
            a += ["--threads", "1"]
        if r.random() < 0.08:
            a += ["--close-holes"]
        if r.random() < 0.1:
            a += ["--reference", r.choice(["morphed", "bind", "first-frame"])]
        if r.random() < 0.1:
            a += ["--weighting", "uniform"]
        if r.random() < 0.3:
            a += ["-q"]
        # Big characters bake at a low rate so that a case stays short.
        if fps:
            a += ["--fps", fps]
        elif self.input_size > 150000:
            a += ["--fps", r.choice(["2", "5"])]
        elif r.random() < 0.1:
            # 120 fps only on tiny characters: elbow at 120 fps is a legitimate 10 s bake.
            a += ["--fps", r.choice(["1", "120"]) if self.input_size < 20000 else "1"]
        return a + extra

    def run(self, argv, tag, **kw):
        r = run_cmd(argv, self.dir, self.opts, os.path.join(self.dir, tag), **kw)
        self.runs.append((tag, r))
        return r

    # -- the generic checks
    def check_run(self, r, out_dir=None, inputs_named=None, signalled=False, write_failure=False):
        """Exit code, signal, time and memory, the refusal message, and (with out_dir) the outputs."""
        msg = r.stderr.decode("utf-8", "replace")
        killed9 = bool(signalled and r.sent and r.signal == signal.SIGKILL)
        if not self._check_process(r, msg, killed9):
            return
        if r.code == 2:
            self._check_refusal(msg, inputs_named or [self.input_path])
        if out_dir is None:
            return
        frames, temps, others = list_output(out_dir)
        if temps and not killed9:
            self.fail("temp-left", ", ".join(sorted(temps)[:5]))
        bad = check_frames(out_dir, frames)
        if bad:
            self.fail("bad-output", bad)
        if r.code == 0:
            self._check_complete_output(r, out_dir, frames, others)
        elif r.code in (2, 130) or killed9:
            self._check_partial_output(r, out_dir, frames, msg, killed9, write_failure)

    def _check_process(self, r, msg, killed9):
        """Timeout, death by a signal, memory, time, the exit code; False when the rest cannot be checked."""
        small = self.input_size < SMALL_INPUT
        if r.timed_out:
            self.fail("timeout", "no exit within %g s (killed)" % self.opts.timeout)
            return False
        if r.signal is not None and not killed9:
            self.fail("signal", "killed by %s%s" % (signal.Signals(r.signal).name,
                                                   " (we sent %s at %.3f s)" % (signal.Signals(r.sent[0]).name, r.sent[1])
                                                   if r.sent else ""))
            return False
        if small and r.rss_kb > self.opts.max_rss_mb * 1024:
            self.fail("memory", "peak RSS %d MB for an input of %d bytes" % (r.rss_kb // 1024, self.input_size))
        if small and r.seconds > self.opts.max_seconds and self.kind != "signal":
            self.fail("slow", "%.1f s for an input of %d bytes" % (r.seconds, self.input_size))
        allowed = {0, 2} | ({130} if r.sent else set())
        if r.code not in allowed and not killed9:
            self.fail("exit-%s" % r.code, first_line(msg))
        return True

    def _check_refusal(self, msg, names):
        """An exit-2 message names the input and is one short line."""
        if not any(n and (n in msg or os.path.basename(n) in msg) for n in names):
            self.fail("message-no-file", first_line(msg))
        # The refusal itself: notes and warnings printed before the first
        # frame (the bake's verdict, open parts) may come before it.
        refusal = [l for l in msg.splitlines() if l.strip() and not l.startswith(("note: ", "warning: ", "estimate: "))]
        size = sum(len(l) + 1 for l in refusal)
        if size > self.opts.max_message:
            self.fail("message-long", "%d bytes: %s" % (size, first_line(msg)))
        elif len(refusal) > 1:
            self.fail("message-multiline", "%d lines: %s" % (len(refusal), first_line(msg)))

    def _check_complete_output(self, r, out_dir, frames, others):
        """After exit 0: the rig glb (--format rig) and a volume.csv with one row per frame file."""
        if "--format" in r.argv and r.argv[r.argv.index("--format") + 1] == "rig":
            rigs = [o for o in others if o.endswith(".glb")]
            if not rigs:
                self.fail("bad-output", "exit 0 but no rig glb")
            for g in rigs:
                err = check_glb(os.path.join(out_dir, g))
                if err:
                    self.fail("bad-output", "%s: %s" % (g, err))
        csv = os.path.join(out_dir, "volume.csv")
        if not os.path.isfile(csv):
            self.fail("bad-output", "exit 0 but no volume.csv")
        else:
            fmt = r.argv[r.argv.index("--format") + 1] if "--format" in r.argv else "obj"
            err = check_csv(csv, len(frames) if fmt in ("obj", "glb") else None)
            if err:
                self.fail("bad-output", "volume.csv: " + err)

    def _check_partial_output(self, r, out_dir, frames, msg, killed9, write_failure):
        """After exit 2, 130 or kill -9: the frames left are a prefix, none on a refusal, no report on 130."""
        gaps = gap_after_prefix(frames)
        if gaps and not killed9:  # after kill -9 frames of several threads may be missing in between
            self.fail("partial-gap", "exit %s left frames %s after a gap (%d frames in all)"
                      % (r.code if r.code is not None else "SIGKILL", gaps[:5], len(frames)))
        if r.code == 2 and frames and not write_failure:
            self.fail("partial-output", "exit 2 (%s) but %d frame files left" % (first_line(msg)[:100], len(frames)))
        if r.code == 130 and os.path.exists(os.path.join(out_dir, "volume.csv")):
            self.fail("partial-output", "exit 130 but volume.csv written")


class Case(CaseBase, BakeCases, FarmCases, DiffCases):
    """A case of any kind: execute() draws the kind and runs it."""

    def execute(self):
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)
        kinds = KINDS
        if self.opts.only:
            kinds = [(k, w) for k, w in kinds if k == self.opts.only]
        self.kind = self.rng.choices([k for k, _ in kinds], [w for _, w in kinds])[0]
        if self.kind == "diff" and not self.opts.diff_base:
            self.kind = "mutation"
        try:
            getattr(self, self.kind + "_case")()
        except Exception as e:  # a bug of the fuzzer itself: report, do not hide
            self.fail("fuzzer-error", "%s: %s" % (type(e).__name__, e))
            with open(os.path.join(self.dir, "fuzzer_error.txt"), "w") as f:
                f.write(traceback.format_exc())
        return self
