"""Running one volskin command under the fuzzer's limits: RLIMIT_AS, no core files, an optional
RLIMIT_FSIZE (a stand-in for a full disk), a wall-clock timeout, one signal delivered after a
delay; stdout and stderr drained through pipes (at most 1 MiB kept of each)."""
import os
import resource
import signal
import subprocess
import threading
import time


class Run:
    """The result of one command: exit code or signal, whether we killed it for time, seconds, peak
    RSS (kB), its output, and the signal we sent as (signal, seconds, handler installed) or None."""
    def __init__(self, argv, code, signal_no, timed_out, seconds, rss_kb, stdout, stderr, sent=None):
        self.argv, self.code, self.signal, self.timed_out = argv, code, signal_no, timed_out
        self.seconds, self.rss_kb, self.stdout, self.stderr, self.sent = seconds, rss_kb, stdout, stderr, sent


def handler_installed(pid, sig):
    """Whether process pid catches sig now (/proc/PID/status SigCgt); None when unknown."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("SigCgt:"):
                    return bool((int(line.split()[1], 16) >> (sig - 1)) & 1)
    except (OSError, ValueError):
        pass
    return None


def _drain(stream, captured, name):
    """Reads stream to its end, keeping the first MiB in captured[name] and the size in name_size."""
    chunks, size = [], 0
    while True:
        b = stream.read1(65536) if hasattr(stream, "read1") else stream.read(65536)
        if not b:
            break
        if size < (1 << 20):
            chunks.append(b)
        size += len(b)
    captured[name] = b"".join(chunks)[:1 << 20]
    captured[name + "_size"] = size


def _wait(p, timeout, send):
    """Waits for p, sending send = (signal, delay_s) once and SIGKILL to its group past timeout.
    Returns (wait status, rusage, sent, timed_out, seconds)."""
    t0 = time.monotonic()
    sent, timed_out = None, False
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid:
            break
        now = time.monotonic() - t0
        if send and sent is None and now >= send[1]:
            installed = handler_installed(p.pid, send[0])
            os.kill(p.pid, send[0])
            sent = (send[0], now, installed)
        if now > timeout and not timed_out:
            timed_out = True
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        nap = 0.002 if now < 0.1 else 0.01
        if send and sent is None:
            nap = min(nap, max(0.0001, send[1] - now))
        time.sleep(nap)
    return status, ru, sent, timed_out, time.monotonic() - t0


def run_cmd(argv, cwd, opts, log_prefix, send=None, fsize=None):
    """Runs argv with the time and memory limits. send = (signal, delay_s) to deliver once."""
    mem = opts.mem_mb << 20

    def limits():  # runs in the child between fork and exec: only async-safe calls
        resource.setrlimit(resource.RLIMIT_AS, (mem, mem))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))

    if fsize is not None:
        # An ignored SIGXFSZ survives exec: writes beyond the limit then fail with EFBIG instead of killing.
        argv = ["/bin/sh", "-c", 'trap "" XFSZ; exec "$0" "$@"'] + list(argv)

    # Pipes, not files: RLIMIT_FSIZE would also cut files we let the child write its messages to.
    p = subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=limits, start_new_session=True)
    captured = {}
    readers = [threading.Thread(target=_drain, args=(p.stdout, captured, "out")),
               threading.Thread(target=_drain, args=(p.stderr, captured, "err"))]
    for t in readers:
        t.start()
    status, ru, sent, timed_out, seconds = _wait(p, opts.timeout, send)
    p.returncode = 0  # reaped above; keeps Popen from waiting again
    try:
        os.killpg(p.pid, signal.SIGKILL)  # anything the command left behind holding the pipes
    except (ProcessLookupError, PermissionError):
        pass
    for t in readers:
        t.join()
    p.stdout.close()
    p.stderr.close()
    code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else None
    sig = os.WTERMSIG(status) if os.WIFSIGNALED(status) else None
    stdout, stderr = captured.get("out", b""), captured.get("err", b"")
    if log_prefix:
        with open(log_prefix + ".stderr", "wb") as f:
            f.write(stderr)
    return Run(argv, code, sig, timed_out, seconds, ru.ru_maxrss, stdout, stderr, sent)
