"""The `volskin diff` cases: two copies of a small reference bake (OBJ or glb frames and their
volume.csv), one of them edited (a moved vertex, nan / inf / garbage numbers, a short or missing v
line, truncated or random bytes, a missing frame, a damaged report, a frame that is a folder, a fifo
or /dev/zero), and the exit code diff must give for that edit. A mixin of case.Case."""
import json
import math
import os
import shutil
import struct

from .checks import FRAME_RE, first_line
from .gltf_doc import parse_glb

# The edits, in the order they are drawn, and the exit codes diff may give for each.
DIFF_EDITS = ["same", "coord", "nan", "inf", "garbage_num", "short_v", "drop_v", "truncate", "drop_frame",
              "csv_header", "csv_nan", "csv_drop_row", "csv_garbage", "csv_empty", "csv_missing",
              "frame_dir", "frame_fifo", "frame_zero", "binary", "face_range", "files_direct",
              "csv_direct", "missing_side", "csv_value"]
DIFF_EXPECT = {"same": {0}, "coord": {1}, "nan": {2}, "inf": {2}, "garbage_num": {2}, "short_v": {2},
               "drop_v": {1, 2}, "truncate": {1, 2}, "drop_frame": {1}, "csv_header": {2}, "csv_nan": {2},
               "csv_drop_row": {1, 2}, "csv_garbage": {2}, "csv_empty": {2}, "csv_missing": {0, 1},
               "frame_dir": {1, 2}, "frame_fifo": {1, 2}, "frame_zero": {2}, "binary": {2}, "face_range": {2},
               "files_direct": {0, 1}, "csv_direct": {0, 1}, "missing_side": {2}, "glb_nan": {2},
               "glb_coord": {1}, "csv_value": {1}}
OBJ_VERTEX_EDITS = ("coord", "nan", "inf", "garbage_num", "short_v", "drop_v")
CSV_EDITS = ("csv_header", "csv_nan", "csv_drop_row", "csv_garbage", "csv_empty", "csv_missing", "csv_value")


class DiffCases:
    """The diff case kind of case.Case (needs opts.diff_base, the reference bakes)."""

    def diff_case(self):
        """Two copies of a reference bake, one edited; diff's exit code must be the edit's."""
        r = self.rng
        fmt = r.choice(["obj", "obj", "glb"])
        src = self.opts.diff_base[fmt]
        a, b = os.path.join(self.dir, "A"), os.path.join(self.dir, "B")
        shutil.copytree(src, a)
        shutil.copytree(src, b)
        target_dir = r.choice([a, b])
        frames = sorted(f for f in os.listdir(target_dir) if FRAME_RE.match(f))
        what = r.choice(DIFF_EDITS)
        if fmt == "glb" and what in OBJ_VERTEX_EDITS + ("face_range",):
            what = r.choice(["glb_nan", "glb_coord", "binary", "truncate"])
        expect = DIFF_EXPECT[what]
        fpath = os.path.join(target_dir, r.choice(frames))
        named = self._diff_edit(what, fpath, target_dir, frames, [a, b])
        if what == "binary" and fmt == "obj":
            expect = {1, 2}  # random bytes may still read as numbers
        args = [self.opts.volskin, "diff", a, b]
        if what == "files_direct":
            args = [self.opts.volskin, "diff", os.path.join(a, frames[0]), os.path.join(b, frames[-1])]
            expect = {0} if frames[0] == frames[-1] else {0, 1}
        elif what == "csv_direct":
            args = [self.opts.volskin, "diff", os.path.join(a, "volume.csv"), os.path.join(b, "volume.csv")]
        self.notes = ["diff case: %s on %s (%s frames)" % (what, os.path.relpath(fpath, self.dir), fmt),
                      "expected exit %s" % sorted(expect)]
        if r.random() < 0.3:
            args += ["--csv", os.path.join(self.dir, "diff.csv")]
        rr = self.run(args, "diff")
        if rr.timed_out or rr.signal is not None:
            self.check_run(rr)
            return
        self._diff_check(rr, what, expect, named + [a, b])

    def _diff_check(self, rr, what, expect, named):
        """The exit code is the one expected; an exit-2 message names a file and is short."""
        msg = rr.stderr.decode("utf-8", "replace") + rr.stdout.decode("utf-8", "replace")
        if rr.code not in (0, 1, 2):
            self.fail("diff-exit-%s" % rr.code, first_line(msg))
        elif rr.code not in expect:
            cls = "diff-says-0" if rr.code == 0 else "diff-exit-%d-not-%s" % (rr.code, "-".join(map(str, sorted(expect))))
            self.fail(cls, "%s: exit %d, expected %s: %s" % (what, rr.code, sorted(expect), first_line(msg)))
        if rr.code == 2 and not any(os.path.basename(n) in msg or n in msg for n in named):
            self.fail("diff-message-no-file", "%s: %s" % (what, first_line(msg)))
        if rr.code == 2 and len(rr.stderr) > self.opts.max_message:
            self.fail("diff-message-long", "%d bytes" % len(rr.stderr))

    def _diff_edit(self, what, fpath, target_dir, frames, sides):
        """Applies the edit to target_dir (fpath: the frame drawn); returns the files a refusal may name."""
        r = self.rng
        csv = os.path.join(target_dir, "volume.csv")
        if what in OBJ_VERTEX_EDITS:
            self._diff_edit_vertex(what, fpath)
        elif what == "truncate":
            data = open(fpath, "rb").read()
            open(fpath, "wb").write(data[:r.randrange(len(data))])
        elif what == "drop_frame":
            os.remove(os.path.join(target_dir, frames[-1]))
            return list(sides)
        elif what == "face_range":
            with open(fpath, "a") as f:
                f.write("f 1 2 %d\n" % r.choice([99999, 0, -99999]))
        elif what == "binary":
            data = bytearray(open(fpath, "rb").read())
            for _ in range(64):
                data[r.randrange(len(data))] = r.randrange(256)
            open(fpath, "wb").write(bytes(data))
        elif what in CSV_EDITS:
            self._diff_edit_csv(what, csv)
            return [csv]
        elif what in ("frame_dir", "frame_fifo", "frame_zero"):
            os.remove(fpath)
            if what == "frame_dir":
                os.makedirs(fpath)
            elif what == "frame_fifo":
                os.mkfifo(fpath)
            else:
                os.symlink("/dev/zero", fpath)
        elif what == "glb_nan" or what == "glb_coord":
            self._diff_edit_glb(what, fpath)
        elif what == "missing_side":
            shutil.rmtree(target_dir)
            return [target_dir]
        return [fpath]

    def _diff_edit_vertex(self, what, fpath):
        """One v line of an OBJ frame moved, made non-finite or unreadable, cut short or removed."""
        r = self.rng

        def edit_v(fn):
            lines = open(fpath).read().split("\n")
            vs = [i for i, l in enumerate(lines) if l.startswith("v ")]
            i = r.choice(vs)
            lines[i] = fn(lines[i])
            if lines[i] is None:
                del lines[i]
            open(fpath, "w").write("\n".join(l for l in lines if l is not None))

        def set_coord(v):
            return lambda l: "v %s %s %s" % tuple([v] + l.split()[2:])
        if what == "coord":
            edit_v(lambda l: "v %r %s %s" % (float(l.split()[1]) + 1.0, l.split()[2], l.split()[3]))
        elif what == "nan":
            edit_v(set_coord(r.choice(["nan", "NaN", "-nan", "nan(0x1)"])))
        elif what == "inf":
            edit_v(set_coord(r.choice(["inf", "-inf", "Infinity", "1e309"])))
        elif what == "garbage_num":
            edit_v(set_coord(r.choice(["1.2.3", "0x10", "abc", "1e", "--1", ""])))
        elif what == "short_v":
            edit_v(lambda l: " ".join(l.split()[:3]))
        else:  # drop_v
            edit_v(lambda l: None)

    def _diff_edit_csv(self, what, csv):
        """volume.csv with a renamed column, a nan, a changed volume, a row dropped or garbled, emptied or removed."""
        r = self.rng
        lines = open(csv).read().split("\n")
        if what == "csv_header":
            lines[0] = lines[0].replace("corrected_volume", "volume_corrected")
        elif what == "csv_nan":
            k = r.randrange(1, len([l for l in lines if l]))
            f = lines[k].split(",")
            f[r.choice([5, 7, 8])] = r.choice(["nan", "NaN", "inf", "-inf"])
            lines[k] = ",".join(f)
        elif what == "csv_value":
            k = r.randrange(1, len([l for l in lines if l]))
            f = lines[k].split(",")
            col = 8 if f[8] else 5  # diff compares the exact volume when the report has one
            f[col] = repr(float(f[col]) * 1.5 + 1.0)
            lines[k] = ",".join(f)
        elif what == "csv_drop_row":
            del lines[r.randrange(1, len([l for l in lines if l]))]
        elif what == "csv_garbage":
            lines[r.randrange(1, len([l for l in lines if l]))] = r.choice(["1,2,3", "a,b,c,d,e,f,g,h,i,j,k,l",
                                                                         "\x00\x01", ",,,,,,,,,,,,,,,,,"])
        elif what == "csv_empty":
            lines = []
        if what == "csv_missing":
            os.remove(csv)
        else:
            open(csv, "w").write("\n".join(lines))

    def _diff_edit_glb(self, what, fpath):
        """The first float of a glb frame's first VEC3 float accessor: nan, or moved by 1."""
        data = bytearray(open(fpath, "rb").read())
        jb, _ = parse_glb(bytes(data))
        j = json.loads(jb)
        acc = next(a for a in j["accessors"] if a.get("type") == "VEC3" and a.get("componentType") == 5126)
        bv = j["bufferViews"][acc["bufferView"]]
        off = 28 + len(jb) + bv.get("byteOffset", 0) + acc.get("byteOffset", 0)
        v = struct.unpack_from("<f", data, off)[0]
        struct.pack_into("<f", data, off, math.nan if what == "glb_nan" else v + 1.0)
        open(fpath, "wb").write(bytes(data))
