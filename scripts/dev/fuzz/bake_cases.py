"""The bake cases: a mutated seed baked (and sometimes inspected with info), a signal mid-bake, two
bakes into one folder at once, write failures (RLIMIT_FSIZE), resource bombs (non-regular inputs, a
huge file, small files that explode). A mixin of case.Case: it uses the rng, the folders and the
checks of case.CaseBase."""
import os
import random
import shutil
import signal
import struct
import threading
import time

from .checks import FRAME_RE, check_csv, check_frames, hash_tree, list_output
from .gltf_doc import GLB_MAGIC, Doc, accessor_uses, read_floats, write_floats
from .mutations import m_instances, m_uri, mutate
from .runner import run_cmd

FORMATS = ["obj", "glb", "rig", "none"]


class BakeCases:
    """The bake case kinds of case.Case (each one is the method KIND_case)."""

    def mutation_case(self):
        """A mutated seed baked in the format the index cycles through, sometimes `info` too; the
        input folder must be unchanged after."""
        doc = Doc(self.pick_seed())
        mutate(doc, self.rng)
        self.notes = [self.seed_note(doc)] + doc.notes
        inp = self.write_doc(doc)
        before = hash_tree(self.in_dir)
        fmt = FORMATS[self.index % 4]
        out = os.path.join(self.dir, "out")
        r = self.run(self.bake_args(inp, out, fmt), "bake")
        self.check_run(r, out)
        if self.rng.random() < 0.2:
            args = [self.opts.volskin, "info", inp] + (["--no-exact"] if self.rng.random() < 0.5 else [])
            self.check_run(self.run(args, "info"))
        if hash_tree(self.in_dir) != before:
            self.fail("input-modified", "files in the input folder changed")

    def signal_case(self):
        """SIGTERM, SIGINT or SIGKILL after a drawn delay: exit 130 (a handled signal), no partial
        frame after a gap, no report."""
        r = self.rng
        doc = Doc(self.pick_animated(small=r.random() < 0.8))
        if r.random() < 0.3:
            mutate(doc, r)
        inp = self.write_doc(doc)
        sig = r.choice([signal.SIGTERM, signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
        delay = r.choice([0.0, 0.0005, 0.002, 0.01, 0.03, 0.1, r.uniform(0, 1.0), r.uniform(0, 3.0)])
        fmt = FORMATS[self.index % 4]
        out = os.path.join(self.dir, "out")
        # A high rate makes the bake last long enough to be interrupted half-way.
        argv = self.bake_args(inp, out, fmt, fps="60" if self.input_size > 150000 else "240")
        self.notes = [self.seed_note(doc)] + doc.notes + [
            "send %s after %.4f s" % (signal.Signals(sig).name, delay)]
        run = self.run(argv, "bake", send=(sig, delay))
        if run.sent:
            self.notes.append("sent at %.4f s" % run.sent[1])
        if run.sent and sig != signal.SIGKILL and run.signal == sig:
            if run.sent[2] is False and run.sent[1] < self.opts.handler_grace:
                # Sent while the dynamic loader ran, before any of volskin's code: nothing can catch it.
                self.notes.append("sent before volskin installed its handler (process start-up)")
            else:
                self.fail("signal-not-handled", "%s at %.4f s killed the process instead of exit 130%s"
                          % (signal.Signals(sig).name, run.sent[1],
                             " (no handler installed yet)" if run.sent[2] is False else ""))
            run.signal = None  # already classified
            run.code = 130
        self.check_run(run, out, signalled=True)

    def concurrent_case(self):
        """Two bakes into one folder at once: without --force one must find it locked or not empty;
        the frames and the report left must not mix the two."""
        r = self.rng
        doc = Doc(self.pick_seed(small=r.random() < 0.7))
        inp = self.write_doc(doc)
        out = os.path.join(self.dir, "out")
        if r.random() < 0.5:
            os.makedirs(out)
        fmt = r.choice(["obj", "glb"])
        force = r.random() < 0.4
        skew = r.choice([0.0, 0.0, 0.002, 0.01, 0.05])
        # Different frame counts: mixed output shows in the report's row count.
        fps = ["240", "60"] if self.input_size < 150000 else ["30", "10"]
        argvs = [[self.opts.volskin, "bake", inp, "-o", out, "--format", fmt, "--fps", f, "-q"]
                 + (["--force"] if force else []) for f in fps]
        self.notes = [self.seed_note(doc),
                      "two bakes into one folder at once (fps %s, second %.3f s later%s)"
                      % ("/".join(fps), skew, ", both --force" if force else "")]
        results = self._run_both(argvs, skew)
        codes = [rr.code for rr in results]
        for rr in results:
            if rr.timed_out or rr.signal is not None or rr.code not in (0, 2):
                self.check_run(rr)
        frames, temps, _ = list_output(out)
        if temps:
            self.fail("temp-left", ", ".join(temps[:5]))
        bad = check_frames(out, frames)
        if bad:
            self.fail("bad-output", "after two concurrent bakes: " + bad)
        csv = os.path.join(out, "volume.csv")
        if os.path.isfile(csv) and fmt in ("obj", "glb"):
            err = check_csv(csv, len(frames))
            if err:
                self.fail("concurrent-mixed-output", "exit codes %s; volume.csv: %s" % (codes, err))
        # With --force both may succeed one after the other (the second replaces the first's frames, which the
        # report check above sees if they mix); without it the second must find the folder locked or not empty.
        if codes == [0, 0] and not force:
            self.fail("concurrent-no-lock", "both bakes exited 0 writing into the same folder")
        self.notes.append("exit codes %s" % codes)

    def _run_both(self, argvs, skew):
        """Runs the two commands at once, the second skew seconds later; returns their Runs."""
        results = [None, None]

        def go(k):
            if k:
                time.sleep(skew)
            results[k] = run_cmd(argvs[k], self.dir, self.opts, os.path.join(self.dir, "bake%d" % k))
        ts = [threading.Thread(target=go, args=(k,)) for k in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        for k, rr in enumerate(results):
            self.runs.append(("bake%d" % k, rr))
        return results

    def write_failure_case(self):
        """A stand-in for a full disk: RLIMIT_FSIZE makes writes beyond a size fail with EFBIG. The limit
        is drawn between the sizes of the files a normal bake writes, so some frames fit and some do not."""
        r = self.rng
        doc = Doc(self.pick_animated(small=True))
        inp = self.write_doc(doc)
        fmt = r.choice(["obj", "obj", "glb", "rig"])
        threads = r.choice(["1", "2", "2"])
        ref = os.path.join(self.dir, "ref")
        base = [self.opts.volskin, "bake", inp, "--format", fmt, "--threads", threads, "-q"]
        rr = self.run(base[:3] + ["-o", ref] + base[3:], "reference")
        sizes = sorted(os.path.getsize(os.path.join(dp, f)) for dp, _, fs in os.walk(ref) for f in fs)
        frame_sizes = sorted(os.path.getsize(os.path.join(ref, f)) for f in os.listdir(ref) if FRAME_RE.match(f)) \
            if os.path.isdir(ref) else []
        if rr.code != 0 or not sizes:
            self.notes = [self.seed_note(doc), "reference bake failed: exit %s" % rr.code]
            self.check_run(rr)
            return
        shutil.rmtree(ref, ignore_errors=True)
        # One byte less than some frame: that frame and the larger ones fail, the smaller ones are written.
        limit = r.choice([0, r.randrange(sizes[0], sizes[-1] + 1)] +
                         ([r.choice(frame_sizes) - 1] * 4 if frame_sizes else [sizes[0]]))
        out = os.path.join(self.dir, "out")
        self.notes = [self.seed_note(doc),
                      "RLIMIT_FSIZE %d bytes (files %d..%d bytes; writes beyond the limit fail with EFBIG, as on a "
                      "full disk), --threads %s" % (limit, sizes[0], sizes[-1], threads)]
        r2 = self.run(base[:3] + ["-o", out] + base[3:], "bake", fsize=limit)
        self.check_run(r2, out, inputs_named=[self.input_path, out], write_failure=True)
        if r2.code == 0 and limit < sizes[-1]:
            self.fail("write-failure-exit-0", "exit 0 although files up to %d bytes could not be written (limit %d)"
                      % (sizes[-1], limit))

    def resource_case(self):
        """An input that asks for a lot (a special file, a huge one, counts near the loader's limits,
        thousands of instances, a million frames): a refusal or a bake within the limits."""
        r = self.rng
        what = r.choice(["dev_zero", "fifo", "directory", "big_file", "huge_count", "huge_count", "sparse_max",
                         "instances", "frames_1e6", "empty", "dev_zero_bin"])
        os.makedirs(self.in_dir, exist_ok=True)
        self.notes = ["resource: " + what]
        if what in ("dev_zero", "fifo", "directory", "big_file", "empty"):
            inp = self._resource_special_input(what)
        else:
            inp = self._resource_doc_input(what)
        out = os.path.join(self.dir, "out")
        fmt = r.choice(["none", "obj", "glb"])
        rr = self.run([self.opts.volskin, "bake", inp, "-o", out, "--format", fmt, "-q"], "bake")
        self.check_run(rr, out)
        if r.random() < 0.5:
            self.check_run(self.run([self.opts.volskin, "info", inp], "info"))

    def _resource_special_input(self, what):
        """An input that is not a regular small file: /dev/zero, a fifo, a folder, empty, 1.1 GB (sparse)."""
        ext = self.rng.choice([".glb", ".gltf"])
        inp = os.path.join(self.in_dir, "x" + ext)
        if what == "dev_zero":
            os.symlink("/dev/zero", inp)
        elif what == "fifo":
            os.mkfifo(inp)
        elif what == "directory":
            os.makedirs(inp)
        elif what == "empty":
            open(inp, "wb").close()
        else:
            with open(inp, "wb") as f:
                f.write(GLB_MAGIC + struct.pack("<II", 2, 0xFFFFFFF0))
                f.truncate(self.opts.big_file_mb << 20)  # sparse: no disk blocks
        self.input_path, self.input_size = inp, 0 if what != "big_file" else self.opts.big_file_mb << 20
        return inp

    def _resource_doc_input(self, what):
        """A small seed edited to ask for huge amounts of memory or time; returns the written input."""
        doc = Doc(self.pick_seed(small=True) if what != "frames_1e6" else self.pick_animated())
        if what == "huge_count":
            self._huge_count(doc)
        elif what == "sparse_max":
            self._sparse_max(doc)
        elif what == "instances":
            d = None
            for _ in range(3):
                d = m_instances(doc, random.Random(4095))
                if d:
                    break
            self.notes.append(d or "no skinned node to instance")
        elif what == "frames_1e6":
            for ai in accessor_uses(doc).get("time", []):
                vals = read_floats(doc, ai)
                if vals:
                    n = len(vals)
                    t = [33333.0 * k / max(n - 1, 1) for k in range(n)]
                    write_floats(doc, ai, [[x] for x in t])
                    doc.json["accessors"][ai]["min"], doc.json["accessors"][ai]["max"] = [0.0], [33333.0]
            self.notes.append("every clip spans 0..33333 s (999,991 frames at 30 fps)")
        else:  # dev_zero_bin
            m_uri(doc, _FixedChoice("zero_link"))
        self.notes.insert(1, self.seed_note(doc))
        return self.write_doc(doc)

    def _huge_count(self, doc):
        """An accessor (sometimes every vertex attribute) of 2^25 elements and no data."""
        accs = [i for i, a in enumerate(doc.json.get("accessors", []))]
        i = self.rng.choice(accs)
        acc = doc.json["accessors"][i]
        acc.pop("bufferView", None)
        acc.pop("byteOffset", None)
        acc.pop("sparse", None)
        acc["count"] = 2 ** 25
        if self.rng.random() < 0.5:  # the whole vertex stream
            for ai in set(sum((list(p.get("attributes", {}).values()) for m in doc.json.get("meshes", [])
                               for p in m.get("primitives", [])), [])):
                a = doc.json["accessors"][ai]
                a.pop("bufferView", None)
                a.pop("byteOffset", None)
                a["count"] = 2 ** 25
            self.notes.append("every vertex attribute: count 2^25, no bufferView")
        self.notes.append("accessors[%d].count = 2^25 without bufferView" % i)

    def _sparse_max(self, doc):
        """Near the loader's limit of elements, all zeros but one sparse value: 4 bytes of data."""
        accs = [i for i, a in enumerate(doc.json.get("accessors", [])) if a.get("type") == "VEC3"]
        i = self.rng.choice(accs)
        acc = doc.json["accessors"][i]
        acc.pop("bufferView", None)
        acc.pop("byteOffset", None)
        n = self.rng.choice([2 ** 24, 44739242, 44739243])  # 44739242: the loader's limit for a VEC3
        bvs = doc.json.setdefault("bufferViews", [])
        bvs.append({"buffer": 0, "byteOffset": 0, "byteLength": 4})
        bvs.append({"buffer": 0, "byteOffset": 0, "byteLength": 12})
        acc["count"] = n
        acc["sparse"] = {"count": 1, "indices": {"bufferView": len(bvs) - 2, "componentType": 5121},
                         "values": {"bufferView": len(bvs) - 1}}
        self.notes.append("accessors[%d]: count %d, no bufferView, sparse count 1" % (i, n))


class _FixedChoice(random.Random):
    """A Random whose choice() of a uri mutation returns a fixed one (the resource generators use it)."""
    def __init__(self, value):
        super().__init__(0)
        self.value = value

    def choice(self, seq):
        return self.value if self.value in seq else seq[0]

