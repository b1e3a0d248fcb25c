#!/usr/bin/env python3
"""Writes the minimal reproducers of the mutation fuzzer's findings (tests/fuzz_cases/*.gltf, *.glb)
and their manifest cases.json, from the project's own test data (testdata/features/*.gltf) with
the mutation fuzzer's glTF editor
(scripts/dev/fuzz/gltf_doc.py). Deterministic; Python 3 standard library only.

    python3 tests/fuzz_cases/make_cases.py            # rewrite the files
    scripts/dev/fuzz_mutate.py --replay tests/fuzz_cases   # run them with the fuzzer's checks

Each manifest entry: name, input (a file here, or one made at replay time by "setup"), args (with
{input} and {out} substituted), the issue's finding it reproduces and what was observed when it was
written. The files that need a volskin bake (diff_*) are made by running --volskin once.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts", "dev"))
from fuzz import gltf_doc as fm  # noqa: E402

FEATURES = os.path.join(ROOT, "testdata", "features")
CASES = []


def case(name, input_name, args, finding, observed, setup=None, expect=None):
    CASES.append({"name": name, "input": input_name, "args": args, "finding": finding, "observed": observed,
                  **({"setup": setup} if setup else {}), **({"expect": expect} if expect else {})})


def write(name, seed, edit, glb=False):
    doc = fm.Doc(os.path.join(FEATURES, seed))
    if glb:  # the embedded buffer becomes the BIN chunk
        doc.kind = "glb"
        doc.glb_bin = bytes(doc.buffers[0])
        del doc.json["buffers"][0]["uri"]
        doc.buffer_src[0] = "glb"
    edit(doc)
    data = doc.serialise()
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
    assert len(data) < 50000, name
    return name


def joint_scale(v):
    def edit(doc):
        doc.json["nodes"][1]["scale"] = v
    return edit


BAKE = ["bake", "{input}", "-o", "{out}"]


def make_files():
    case("sigfpe_scale_1e154", write("sigfpe_scale_1e154.gltf", "interp_linear.gltf", joint_scale([1e154] * 3)),
         BAKE, "1: crash (SIGFPE) from non-finite coordinates into CGAL",
         "killed by SIGFPE (the products of 1e154 coordinates overflow inside the exact volume)")
    case("glb_inf_json_scale_1e39", write("glb_inf_json_scale_1e39.gltf", "interp_linear.gltf",
                                          joint_scale([1e39, 1, 1])),
         BAKE + ["--format", "glb", "--oracle", "off"], "2: inf in glb JSON with --oracle off",
         "exit 0; frame_NNNN.glb JSON holds inf in accessor min/max (not JSON; Python's json rejects it); "
         "with the oracle on the same input dies of SIGFPE")
    case("inf_target_scale_1e300", write("inf_target_scale_1e300.gltf", "interp_linear.gltf",
                                         joint_scale([1e300] * 3)),
         BAKE, "3: huge finite transforms giving inf targets",
         "exit 0; volume.csv rows read 'inf' (target_volume, exact_volume); --format glb dies of SIGFPE")

    def number_1e309(doc):
        doc.json["accessors"][0]["count"] = fm.Raw("1e309")
    case("number_1e309", write("number_1e309.gltf", "sparse.gltf", number_1e309), BAKE,
         "4: exit 1 instead of 2 for 1e309",
         "exit 1: volskin: internal error: [json.exception.out_of_range.406] number overflow parsing '1e309'")

    def uri_dot(doc):
        doc.json["buffers"][0]["uri"] = "."
    case("uri_dot", write("uri_dot.gltf", "sparse.gltf", uri_dot), BAKE, "4: exit 1 instead of 2 for uri '.'",
         "exit 1: volskin: internal error: out of memory")

    def glb_len0(doc):
        doc.json["buffers"][0]["byteLength"] = 0
    case("glb_bytelength0", write("glb_bytelength0.glb", "sparse.gltf", glb_len0, glb=True), BAKE,
         "4: exit 1 instead of 2 for GLB buffers[0].byteLength 0",
         "exit 1: volskin: internal error: vector::_M_range_check: __n (which is 0) >= this->size() (which is 0)")
    case("input_directory", "x.gltf", BAKE, "4: exit 1 instead of 2 for an input directory",
         "exit 1: volskin: internal error: basic_filebuf::underflow error reading the file: Is a directory",
         setup="dir")
    case("input_dev_zero", "x.glb", BAKE, "5: unbounded read of /dev/zero",
         "no exit in 20 s; with 300 s and RLIMIT_AS 4 GiB: exit 1 'internal error: out of memory' after 24 s, "
         "peak RSS 1.9 GB", setup="symlink:/dev/zero")
    case("input_fifo", "x.gltf", BAKE, "5: unbounded read of a FIFO", "blocks forever on a FIFO with no writer",
         setup="fifo")

    def uri_fifo(doc):
        doc.json["buffers"][0]["uri"] = "pipe.bin"
    case("buffer_uri_fifo", write("buffer_uri_fifo.gltf", "sparse.gltf", uri_fifo), BAKE,
         "5: unbounded read of a FIFO (as a buffer uri)", "blocks forever", setup="fifo:pipe.bin")

    def uri_zero(doc):
        doc.json["buffers"][0]["uri"] = "zero.bin"
    case("buffer_uri_dev_zero", write("buffer_uri_dev_zero.gltf", "sparse.gltf", uri_zero), BAKE,
         "5: unbounded read of /dev/zero (as a buffer uri)",
         "passes: exit 2 'buffers[0].uri: 'zero.bin' not found' (a non-regular file is refused, though "
         "'not found' is not the reason)",
         setup="symlink:/dev/zero:zero.bin")

    def huge_count(doc):
        for ai in doc.json["meshes"][0]["primitives"][0]["attributes"].values():
            acc = doc.json["accessors"][ai]
            acc.pop("bufferView", None)
            acc.pop("byteOffset", None)
            acc.pop("sparse", None)
            acc["count"] = 2 ** 25
    case("count_2p25_no_bufferview", write("count_2p25_no_bufferview.gltf", "interp_linear.gltf", huge_count),
         BAKE + ["--format", "none"], "6: small file taking gigabytes / minutes (accessor count 2^25, no bufferView)",
         "2.3 KB input: exit 1 'internal error: out of memory' after 24 s at peak RSS 3.4 GB (RLIMIT_AS 4 GiB)")

    def sparse_max(doc):
        acc = doc.json["accessors"][0]
        acc.pop("bufferView", None)
        bvs = doc.json["bufferViews"]
        bvs.append({"buffer": 0, "byteOffset": 0, "byteLength": 4})
        bvs.append({"buffer": 0, "byteOffset": 0, "byteLength": 12})
        acc["count"] = 44739242  # the loader's limit for a VEC3 (2^27 components)
        acc["sparse"] = {"count": 1, "indices": {"bufferView": len(bvs) - 2, "componentType": 5121},
                         "values": {"bufferView": len(bvs) - 1}}
    case("sparse_max_count", write("sparse_max_count.gltf", "interp_linear.gltf", sparse_max),
         BAKE + ["--format", "none"], "6: small file taking gigabytes (sparse accessor at the maximum count)",
         "2.5 KB input: exit 2 (NORMAL has 8 elements but POSITION has 44739242) only after 10 s and 2.05 GB: "
         "the count check comes after the accessor is expanded")

    def instances(doc):
        nodes = doc.json["nodes"]
        start = len(nodes)
        nodes.extend({"mesh": 0, "skin": 0} for _ in range(1535))
        doc.json["scenes"][0]["nodes"].extend(range(start, start + 1535))
    case("instanced_1536", write("instanced_1536.gltf", "interp_linear.gltf", instances),
         BAKE + ["--format", "none"], "6: small file taking minutes (a skinned mesh instanced many times; "
         "1,536 here to stay under 50 KB, the fuzzer makes up to 4,096)",
         "exit 0 after 21 s for 12,288 vertices; linear in the instances (256: 4.2 s, 512: 8.0 s, 1024: 17.9 s) "
         "and all of it the CGAL oracle, one exact volume per component per frame (1024 with --oracle off: 0.14 s)")

    def frames_1e6(doc):
        ai = doc.json["animations"][0]["samplers"][0]["input"]
        n = len(fm.read_floats(doc, ai))
        fm.write_floats(doc, ai, [[33333.0 * k / (n - 1)] for k in range(n)])
        doc.json["accessors"][ai]["min"], doc.json["accessors"][ai]["max"] = [0.0], [33333.0]
    case("frames_1e6", write("frames_1e6.gltf", "interp_linear.gltf", frames_1e6), BAKE + ["--format", "none"],
         "6: small file taking minutes (a clip of 0..33333 s: 999,991 frames at 30 fps, under the 10^6 limit)",
         "2.4 KB input: exit 0 after 160 s (--format none; a frame format would also write 10^6 files)")

    def data_uri_no_base64(doc):
        doc.json["buffers"][0]["uri"] = doc.json["buffers"][0]["uri"].replace(";base64", "")
    case("message_data_uri_echo", write("message_data_uri_echo.gltf", "morph.gltf", data_uri_no_base64), BAKE,
         "11: tinygltf text passed through, long message",
         "exit 2, ~1.1 KB message: 'cannot parse glTF: File not found : data:application/octet-stream,AAAA...' "
         "(the whole uri echoed, no field path)")

    def long_uri(doc):
        doc.json["buffers"][0]["uri"] = "x" * 5000 + ".bin"
    case("message_long_uri", write("message_long_uri.gltf", "sparse.gltf", long_uri), BAKE,
         "11: long message", "exit 2, ~10 KB message: the 5,000-character uri echoed (twice)")

    def bad_uri_type(doc):
        doc.json["buffers"][0]["uri"] = 4294967297
    case("message_multiline", write("message_multiline.gltf", "interp_step.gltf", bad_uri_type), BAKE,
         "11: tinygltf text passed through (two lines, no field path)",
         "exit 2: \"cannot parse glTF: 'uri' is missing from non binary glTF file buffer.\" plus a second line")

    def unterminated(doc):
        doc.json["buffers"][0]["uri"] = "y" * 4000
        doc.post.append(lambda data, r: data[:data.index(b"yyyy") + 4000])  # no closing quote
    case("message_json_excerpt", write("message_json_excerpt.gltf", "sparse.gltf", unterminated), BAKE,
         "11: long message (nlohmann's 'last read' excerpt of an unterminated string)",
         "exit 2, ~4 KB message: 'JSON: syntax error: ... missing closing quote; last read: ...'")


def make_deep(name, depth):
    """Raw text: a deeply nested array in extras (tinygltf converts extras recursively)."""
    with open(os.path.join(FEATURES, "sparse.gltf")) as f:
        text = f.read().rstrip()
    assert text.endswith("}")
    text = text[:-1] + ',"extras":' + "[" * depth + "]" * depth + "}"
    with open(os.path.join(HERE, name), "w") as f:
        f.write(text)
    assert len(text) < 50000
    return name


def edit_report(edit):
    def on_folder(b):
        with open(os.path.join(b, "volume.csv")) as f:
            lines = f.read().split("\n")
        with open(os.path.join(b, "volume.csv"), "w") as f:
            f.write("\n".join(edit(lines)))
    return on_folder


def nan_field(lines):
    fields = lines[2].split(",")
    fields[8] = "nan"  # exact_volume, the volume diff compares
    return lines[:2] + [",".join(fields)] + lines[3:]


def nan_vertex(b):
    path = os.path.join(b, "frame_0001.obj")
    with open(path) as f:
        lines = f.read().split("\n")
    k = next(i for i, l in enumerate(lines) if l.startswith("v "))
    lines[k] = "v nan " + " ".join(lines[k].split()[2:])
    with open(path, "w") as f:
        f.write("\n".join(lines))


def make_diffs(volskin):
    """Two tiny bake folders per case (features/sparse.gltf at 2 fps), B edited."""
    src = os.path.join(FEATURES, "sparse.gltf")
    for name, edit, finding, expect in [
            ("diff_missing_row", edit_report(lambda lines: lines[:2] + lines[3:]),
             "10: diff says 0 (a report row missing)", [1, 2]),
            ("diff_empty_report", edit_report(lambda lines: []),
             "10: diff says 0 with NaN volume differences (an empty report)", [2]),
            ("diff_nan_report", edit_report(nan_field),
             "10: diff says 0 (exact_volume 'nan' in a report: read, then the row falls back to corrected_volume)", [2]),
            ("diff_nan_vertex", nan_vertex,
             "10: diff says 0 (a frame with a NaN vertex, compared as folders; as two files it says 1)", [2])]:
        d = os.path.join(HERE, name)
        shutil.rmtree(d, ignore_errors=True)
        a, b = os.path.join(d, "A"), os.path.join(d, "B")
        subprocess.run([volskin, "bake", src, "-o", a, "--fps", "2", "-q"], check=True)
        shutil.copytree(a, b)
        edit(b)
        case(name, name, ["diff", "{input}/A", "{input}/B"], finding, "exit 0 ('within tolerance')", expect=expect)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--volskin", default=os.path.join(ROOT, "build", "bin", "volskin"))
    opts = ap.parse_args()
    make_files()
    case("deep_extras_20000", make_deep("deep_extras_20000.gltf", 20000), ["info", "{input}"],
         "new: crash (SIGSEGV, stack overflow in libtinygltf) on extras nested 20,000 deep",
         "killed by SIGSEGV (bake and info alike; 10,000 deep still passes)")
    make_diffs(opts.volskin)
    with open(os.path.join(HERE, "cases.json"), "w") as f:
        json.dump(CASES, f, indent=1)
        f.write("\n")
    print("wrote %d cases to %s" % (len(CASES), HERE))


if __name__ == "__main__":
    main()
