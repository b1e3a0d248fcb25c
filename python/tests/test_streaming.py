# Streaming keeps memory flat; two threads bake two characters at once; Ctrl-C stops a bake.
import os
import signal
import threading
import time

import numpy as np

import volskin
from conftest import TESTDATA


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_a_1000_frame_stream_keeps_memory_flat():
    baker = volskin.Baker(volskin.load(str(TESTDATA / "arm.glb")), oracle="off")
    stream = baker.frames(fps=999)  # the 1 s clip: frames 0..999
    assert len(stream) == 1000
    rss = {}
    drift = 0.0
    for f in stream:
        drift = max(drift, abs(f.row["corrected_drift"]))
        if f.index in (100, 999):
            rss[f.index] = rss_bytes()
    frame_bytes = 2 * 1575 * 3 * 8  # positions and normals
    grown = rss[999] - rss[100]
    print(f"RSS after 100 frames {rss[100] / 2**20:.1f} MiB, after 1000 {rss[999] / 2**20:.1f} MiB "
          f"(+{grown / 2**10:.0f} KiB; keeping the 900 frames would be +{900 * frame_bytes / 2**20:.0f} MiB)")
    assert grown < 100 * frame_bytes
    assert drift < 1e-9


def bake_both(ch, out):
    baker = volskin.Baker(ch, skinning="dqs")
    summary = baker.bake(str(out), format="none", report=str(out) + ".csv")
    positions = np.stack([f.positions for f in baker.frames(fps=60)])
    return summary["rows"], positions


def test_two_threads_bake_two_characters_as_one_at_a_time(tmp_path):
    characters = [volskin.load(str(TESTDATA / "arm.glb")), volskin.load(str(TESTDATA / "elbow.gltf"))]
    alone = [bake_both(ch, tmp_path / f"alone{i}") for i, ch in enumerate(characters)]
    together = [None, None]

    def work(i):
        together[i] = bake_both(characters[i], tmp_path / f"together{i}")
    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for (rows_a, pos_a), (rows_b, pos_b) in zip(alone, together):
        assert [r["corrected_volume"] for r in rows_a] == [r["corrected_volume"] for r in rows_b]
        assert np.array_equal(pos_a, pos_b)


def test_keyboard_interrupt_stops_a_bake(tmp_path):
    baker = volskin.Baker(volskin.load(str(TESTDATA / "arm.glb")), oracle="cgal", threads=1, fps=3000)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        baker.bake(str(tmp_path / "out"))  # 3001 frames, each measured by CGAL: tens of seconds
        raise AssertionError("the bake was not interrupted")
    except KeyboardInterrupt:
        pass
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert elapsed < 20, elapsed
    written = sorted(p.name for p in (tmp_path / "out").glob("frame_*.obj"))
    assert written == [f"frame_{k:04d}.obj" for k in range(len(written))]  # a prefix of whole frames


def test_the_gil_is_released_while_a_bake_runs(tmp_path):
    """Python code keeps running beside a bake: the longest pause of a loop on
    this thread while another thread bakes is a small part of the bake's time
    (holding the GIL, the loop would stop for the whole bake)."""
    baker = volskin.Baker(volskin.load(str(TESTDATA / "arm.glb")), fps=2000, oracle="off", threads=1)
    span = {}

    def bake():
        start = time.monotonic()
        baker.bake(str(tmp_path / "out"), format="none", report=str(tmp_path / "volume.csv"))
        span["bake"] = (start, time.monotonic())
    t = threading.Thread(target=bake)
    stamps = []
    t.start()
    while t.is_alive():
        stamps.append(time.monotonic())
    t.join()
    start, end = span["bake"]
    inside = [s for s in stamps if start <= s <= end]
    gaps = [b - a for a, b in zip(inside, inside[1:])]
    print(f"bake {end - start:.2f} s; this thread's longest pause meanwhile {max(gaps):.3f} s")
    assert end - start > 0.2 and max(gaps) < 0.5 * (end - start)
