"""Failures: grouping them by a blurred message (signature), and saving a failing case's inputs,
command lines and reasons under OUT/failures/<class>/case_N/ with the line that replays it."""
import os
import re
import shutil
import stat


def what_was_done(case):
    """The case's recipe without the seed and numbers, to tell apart failures with the same message."""
    steps = [n for n in case.notes if not n.startswith("seed ")]
    blurred = [re.sub(r"\[\d+\]|\d+(\.\d+)?(e[-+]?\d+)?", "", n) for n in steps[:2]]
    return "; ".join(blurred)[:80]


def signature(cls, detail):
    """Groups failures: the class plus the message with numbers, paths and quoted names blurred."""
    d = re.sub(r"/[^\s:'\"]+", "PATH", detail)
    d = re.sub(r"'[^']*'", "'X'", d)
    d = re.sub(r"\d+(\.\d+)?(e[-+]?\d+)?", "N", d)
    return cls + ": " + d[:110]


def copy_inputs(in_dir, dest):
    """Copies a case's input folder: regular files under 32 MiB, symbolic links as links, a fifo as a
    note that says how to make it again."""
    for dirpath, dirs, files in os.walk(in_dir):
        rel = os.path.relpath(dirpath, in_dir)
        os.makedirs(os.path.join(dest, rel), exist_ok=True)
        for name in files + [d for d in dirs if os.path.islink(os.path.join(dirpath, d))]:
            p = os.path.join(dirpath, name)
            st = os.lstat(p)
            q = os.path.join(dest, rel, name)
            if stat.S_ISLNK(st.st_mode):
                os.symlink(os.readlink(p), q)
            elif stat.S_ISREG(st.st_mode) and st.st_size < (32 << 20):
                shutil.copy2(p, q)
            elif stat.S_ISFIFO(st.st_mode):
                with open(q + ".IS_A_FIFO", "w") as f:
                    f.write("mkfifo %s\n" % name)
        for d in dirs:
            if not os.path.islink(os.path.join(dirpath, d)):
                os.makedirs(os.path.join(dest, rel, d), exist_ok=True)


def write_reason(path, case, opts, cls, detail):
    """reason.txt: the class and detail, how to replay the case, its notes and every command it ran."""
    with open(path, "w") as f:
        f.write("class: %s\n%s\n\ncase %d (%s), seed %r\n" % (cls, detail, case.index, case.kind, opts.seed))
        f.write("replay: scripts/dev/fuzz_mutate.py --seed %s --case %d%s --keep\n\n"
                % (opts.seed, case.index, " --only " + opts.only if opts.only else ""))
        for n in case.notes:
            f.write("  - %s\n" % n)
        for tag, r in case.runs:
            f.write("\n$ %s\n" % " ".join(r.argv).replace(case.dir + "/", ""))
            f.write("exit %s, signal %s, timed out %s, %.2f s, peak RSS %d MB\n"
                    % (r.code, r.signal, r.timed_out, r.seconds, r.rss_kb // 1024))
            f.write("stderr (%d bytes): %s\n" % (len(r.stderr), r.stderr[:2000].decode("utf-8", "replace")))


def save_failure(case, opts, counts):
    """Saves the case once per failure class, at most opts.keep_per_class cases a class (counts: so far)."""
    for cls, detail in case.failures:
        slug = re.sub(r"[^A-Za-z0-9_.-]+", "_", cls)
        counts[slug] = counts.get(slug, 0) + 1
        if counts[slug] > opts.keep_per_class:
            continue
        dest = os.path.join(opts.out, "failures", slug, "case_%06d" % case.index)
        if os.path.exists(dest):
            continue
        os.makedirs(dest)
        if os.path.isdir(case.in_dir):
            copy_inputs(case.in_dir, os.path.join(dest, "in"))
        write_reason(os.path.join(dest, "reason.txt"), case, opts, cls, detail)
