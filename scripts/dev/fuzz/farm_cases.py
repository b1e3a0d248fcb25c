"""The farm cases: a plan of a small seed, then its manifest tampered with before its tasks and
merge, a chunk file damaged between the tasks and the merge, or a merged VAT folder tampered with
before `diff`. A mixin of case.Case."""
import hashlib
import json
import math
import os
import re
import shutil
import struct

from .checks import ANY_FRAME_RE, VAT_JSON_READ, first_line, hash_tree, list_output
from .gltf_doc import Doc


class FarmCases:
    """The farm case kind of case.Case: a plan's manifest, chunk files, VAT folders."""

    def farm_case(self):
        """A plan of a small seed, then one of: its manifest tampered with (folders that escape, header
        options plan refuses, frames past the clip, a changed input, random bytes) before its tasks and
        merge; a chunk file damaged between the tasks and the merge; a merged VAT folder tampered with
        before `diff`. Every run exits 0 or 2 (75 never: these are permanent errors), names a file of the
        farm on exit 2, writes nothing outside the farm, leaves no temporary file, and a merge that refuses
        moves no frame into the bake folder."""
        r = self.rng
        doc = Doc(self.pick_animated(small=True))
        inp = self.write_doc(doc)
        before = hash_tree(self.in_dir)
        escape = os.path.join(self.dir, "escape")
        os.makedirs(escape)
        with open(os.path.join(escape, "frame_0000.obj"), "w") as f:
            f.write("the victim's\n")
        farm = os.path.join(self.dir, "farm")
        fmt = r.choice(["obj", "glb", "rig", "vat", "none"])
        target = r.choice(["manifest", "manifest", "chunk", "chunk"] + (["vat_folder"] if fmt == "vat" else []))
        argv = [self.opts.volskin, "plan", inp, "-o", farm, "--chunk", str(r.choice([1, 2, 3, 5, 10])),
                "--format", fmt, "--fps", r.choice(["2", "5", "10"]), "--oracle", "off", "-q"]
        self.notes = [self.seed_note(doc), "farm case: %s, format %s" % (target, fmt)]
        rp = self.run(argv, "plan")
        self.check_run(rp)
        if rp.code != 0:
            return
        manifest = os.path.join(farm, "plan.jsonl")
        lines = open(manifest, "rb").read().split(b"\n")[:-1]
        if target == "manifest":
            self.notes.append(self.tamper_manifest(manifest, lines, inp))
        tasks = len(lines) - 1
        for i in range(min(tasks, 12)):
            rt = self.run([self.opts.volskin, "bake", "-q", "--task", str(i), manifest], "task")
            self.farm_check(rt, [manifest, farm, inp], farm)
        if tasks > 12:
            return
        if target == "chunk":
            what = self.damage_chunk(farm)
            if what is None:
                return
            self.notes.append(what)
        rm = self.run([self.opts.volskin, "merge", farm], "merge")
        self.farm_check(rm, [manifest, farm, inp], farm)
        if rm.code == 2 and target == "chunk":
            for dirpath, dirs, files in os.walk(farm):
                if "chunks" in dirs and any(ANY_FRAME_RE.match(n) for n in files):
                    self.fail("farm-moved-on-refusal", "merge exit 2 but frames moved into %s"
                              % os.path.relpath(dirpath, self.dir))
        if target == "vat_folder" and rm.code == 0:
            self.tamper_vat_folder(farm)
        if hash_tree(escape) != {"frame_0000.obj": hashlib.sha256(b"the victim's\n").hexdigest()}:
            self.fail("farm-escape", "a file outside the farm was written: %s" % sorted(hash_tree(escape)))
        if hash_tree(self.in_dir) != before:
            self.fail("input-modified", "files in the input folder changed")

    def farm_check(self, r, names, farm):
        if r.code == 75:
            msg = r.stderr.decode("utf-8", "replace")
            self.fail("farm-exit-75", "a permanent error called worth retrying: " + first_line(msg))
            return
        self.check_run(r, inputs_named=names)
        _, temps, _ = list_output(farm)
        temps = [t for t in temps if "/chunks/" not in "/" + t]
        if temps:
            self.fail("temp-left", ", ".join(sorted(temps)[:5]))

    def tamper_manifest(self, manifest, lines, inp):
        r = self.rng
        header, tasks = json.loads(lines[0]), [json.loads(l) for l in lines[1:]]
        k = r.randrange(len(tasks))
        what = r.choice(["folder", "folder", "bake_args", "last", "format", "input", "field", "bytes"])
        if what == "folder":
            tasks[k]["folder"] = r.choice(["../escape", os.path.join(self.dir, "escape"), "x/../../escape",
                                           "a\u0000b", "x" * 5000, "", ".", "..", "/"])
        elif what == "bake_args":
            header["bake_args"].append(r.choice([
                "--report-components=" + os.path.join(self.dir, "escape", "c.csv"),
                "--report=" + os.path.join(self.dir, "escape", "r.csv"), "--output=" + os.path.join(self.dir, "escape"),
                "--force=true", "--frames=0-1", "--format=zip", "--format=obj", "--fps=-1", "--max-frames=0",
                "--normal-smoothing=1000000000", "--start=nan", "stray.gltf", "--check=" + self.dir]))
        elif what == "last":
            tasks[k]["last"] = r.choice([2000000000, 40000, 999, tasks[k]["first"] + 100, 2 ** 64 - 1, -1])
        elif what == "format":
            header["format"] = r.choice(["zip", "", "OBJ", "vat" if header["format"] != "vat" else "obj"])
        elif what == "input":
            tasks[k][r.choice(["input_hash", "input_bytes"])] = r.choice(["fnv1a64:0000000000000000", 1, "x"])
        elif what == "field":
            del tasks[k][r.choice(list(tasks[k].keys()))]
        text = "\n".join([json.dumps(header)] + [json.dumps(t) for t in tasks]) + "\n"
        data = bytearray(text.encode())
        if what == "bytes":
            for _ in range(r.choice([1, 4, 16])):
                data[r.randrange(len(data))] = r.randrange(256)
        open(manifest, "wb").write(bytes(data))
        return "manifest: %s (task %d)" % (what, k)

    def damage_chunk(self, farm):
        r = self.rng
        files = []
        for dirpath, _, names in os.walk(farm):
            if "/chunks/" in dirpath + "/":
                files += [os.path.join(dirpath, n) for n in names
                          if ANY_FRAME_RE.match(n) or n in ("volume.csv", "vat_errors.bin")]
        if not files:
            return None
        path = r.choice(sorted(files))
        data = open(path, "rb").read()
        what = r.choice(["truncate", "empty", "random", "nan", "inf", "big", "append", "delete", "symlink", "rename"])
        if what == "truncate":
            data = data[:r.randrange(max(1, len(data)))]
        elif what == "empty":
            data = b""
        elif what == "random":
            data = bytes(r.randrange(256) for _ in range(max(1, len(data))))
        elif what in ("nan", "inf", "big") and len(data) >= 8 and path.endswith((".rigdelta", ".vatframe", ".bin")):
            v = {"nan": math.nan, "inf": math.inf, "big": 1e39}[what]
            at = 8 * r.randrange(len(data) // 8)
            data = data[:at] + struct.pack("<d", v) + data[at + 8:]
        elif what in ("nan", "inf", "big") and path.endswith(".obj"):
            data = re.sub(rb"\nv [^ ]+", b"\nv " + {"nan": b"nan", "inf": b"inf", "big": b"1e400"}[what], data, count=1)
        elif what == "append":
            data += b"\0" * 24
        if what == "delete":
            os.remove(path)
        elif what == "symlink":
            os.remove(path)
            os.symlink(os.path.join(self.dir, "escape", "frame_0000.obj"), path)
        elif what == "rename":
            os.rename(path, path + ".glb" if not path.endswith(".glb") else path[:-4] + ".obj")
        else:
            open(path, "wb").write(data)
        return "chunk: %s %s" % (what, os.path.relpath(path, self.dir))

    def tamper_vat_folder(self, farm):
        r = self.rng
        folders = [d for d, _, names in os.walk(farm) if "vat.json" in names]
        if not folders:
            return
        folder = r.choice(sorted(folders))
        copy = folder + "_original"
        shutil.copytree(folder, copy)
        name = r.choice(["vat.json", "positions.exr", "normals.exr", "mesh.glb", "volume.csv"])
        path = os.path.join(folder, name)
        if not os.path.exists(path):
            return
        data = bytearray(open(path, "rb").read())
        what = r.choice(["truncate", "flip", "delete", "json"] if name == "vat.json" else ["truncate", "flip", "delete"])
        if what == "truncate":
            data = data[:r.randrange(max(1, len(data)))]
        elif what == "flip":
            for _ in range(r.choice([1, 8, 64])):
                data[r.randrange(len(data))] = r.randrange(256)
        elif what == "json":
            j = json.loads(bytes(data))
            key = r.choice(sorted(j.keys()))
            j[key] = r.choice([None, -1, 1e39, "x", [], {}])
            what = "json %s=%s" % (key, json.dumps(j[key]))
            data = bytearray(json.dumps(j).encode())
        if what == "delete":
            os.remove(path)
        else:
            open(path, "wb").write(bytes(data))
        self.notes.append("vat folder: %s %s" % (what, name))
        if what.startswith("json ") and what.split()[1].split("=")[0] not in VAT_JSON_READ:
            what = "json-unread"  # a key diff does not need (a description for engines): exit 0 is right
        rd = self.run([self.opts.volskin, "diff", folder, copy, "--tolerance-position", "0", "--tolerance-volume", "0"],
                      "diff")
        msg = rd.stderr.decode("utf-8", "replace") + rd.stdout.decode("utf-8", "replace")
        if rd.timed_out or rd.signal is not None:
            self.check_run(rd)
        elif rd.code not in (0, 1, 2):
            self.fail("diff-exit-%s" % rd.code, first_line(msg))
        elif rd.code == 2 and not (folder in msg or copy in msg or name in msg):
            self.fail("diff-message-no-file", first_line(msg))
        elif rd.code == 0 and name not in ("volume.csv",) and what not in ("flip", "json-unread"):
            self.fail("diff-says-0", "%s %s of a VAT folder: diff exit 0" % (what, name))

