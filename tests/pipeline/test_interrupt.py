"""Ctrl-C, SIGTERM and a killed parent stop the work: worker processes are not waited for, not
left behind, and no partial result or recording is left on disk."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest

from seadeploy.sweep.execute import close_pool, iter_results

from .conftest import SCENARIOS

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc (Linux)")


def _alive(pid: int) -> bool:
    """The process exists and is not a zombie (a container's init may never reap an orphan)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def _children(pid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if int(p.joinpath("stat").read_text().rsplit(")", 1)[1].split()[1]) == pid:
                    out.append(int(p.name))
            except (FileNotFoundError, ProcessLookupError, IndexError, ValueError):
                pass
    return out


def _wait_for(cond, timeout_s: float) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(0.1)
    return cond()


def _sleep_and_return(seconds: float) -> str:
    time.sleep(seconds)
    return "finished"


def test_an_abandoned_pool_terminates_its_running_work():
    """Shut down with ``wait``, a pool lets each worker finish its running task and the one queued
    behind it. Abandoned, its workers are terminated: no 60 s task finishes."""
    pool = ProcessPoolExecutor(max_workers=2, mp_context=mp.get_context("spawn"))
    futures = [pool.submit(_sleep_and_return, 60.0) for _ in range(4)]
    assert _wait_for(lambda: sum(f.running() for f in futures) >= 2, 60.0)
    procs = list(pool._processes.values())
    close_pool(pool, abandon=True)
    assert not any(p.is_alive() for p in procs)
    assert not any(f.done() and not f.cancelled() and f.exception() is None for f in futures)


def _sleepy_chunk(spec, indices):
    """Chunk 0 at once; the others after 60 s, leaving a file each (``spec``: their folder)."""
    if indices[0] > 0:
        time.sleep(60.0)
        Path(spec, f"chunk{indices[0]}").touch()
    return [{"index": i} for i in indices]


def test_a_sweep_pool_closed_early_terminates_its_workers(tmp_path):
    """The consumer of a process-pool sweep stopping (an interrupt, an error) ends the workers
    at once: none of the chunks they were running finishes."""
    before = set(mp.active_children())
    results = iter_results(str(tmp_path), [0, 1, 2, 3], scheduler="processes", workers=2, chunk=1,
                           _task=_sleepy_chunk)
    assert next(results) == [{"index": 0}]
    workers = [p for p in mp.active_children() if p not in before]
    assert workers
    results.close()
    assert not any(p.is_alive() for p in workers)
    assert os.listdir(tmp_path) == []


_ORPHAN = """
import multiprocessing as mp, os, signal, sys, time
from concurrent.futures import ProcessPoolExecutor
from seadeploy.sweep.execute import pool_worker_init
if __name__ == "__main__":
    pool = ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn"), initializer=pool_worker_init,
                               initargs=(os.getpid(),))
    f = pool.submit(time.sleep, 60.0)
    while not f.running():
        time.sleep(0.05)
    time.sleep(float(sys.argv[1]))  # 0: the worker still starts up; 3: it sleeps in the task
    print(*[p.pid for p in pool._processes.values()], flush=True)
    os.kill(os.getpid(), signal.SIGKILL)
"""


@pytest.mark.parametrize("delay_s", [0.0, 3.0])
def test_a_worker_ends_when_its_parent_is_killed(delay_s):
    """A parent killed outright (SIGKILL) cannot clean up; its pool workers end by themselves
    (before, they finished their task and then blocked for ever on the result pipe), whether
    the worker was still starting up (importing the simulator) or inside its task."""
    p = subprocess.run([sys.executable, "-c", _ORPHAN, str(delay_s)], capture_output=True, text=True, timeout=120)
    assert p.returncode == -signal.SIGKILL
    pids = [int(x) for x in p.stdout.split()]
    assert len(pids) == 1
    assert _wait_for(lambda: not _alive(pids[0]), 15.0), "the orphaned worker is still running"


def test_sigterm_stops_a_mission_at_once_and_leaves_nothing(tmp_path):
    """``seadeploy run`` with a recording: three capsules on the sloping seabed, the first inflated
    in the recording process and the other two on two worker processes. Sent SIGTERM while they run: exit code 143 and one line, the workers terminated, no results, no recording,
    no temporary file. (Python's default SIGTERM left the recording's temporary file and two
    orphaned workers.)"""
    out = tmp_path / "out"
    out.mkdir()
    cmd = [sys.executable, "-m", "seadeploy", "run", str(SCENARIOS / "bluefin21_deep.yaml"),
           "--set", "payload.count=3", "--set", "fidelity.inflation.element_size_m=0.014",
           "--record", str(out / "m.rrd"), "--results", str(out / "m.json")]
    env = dict(os.environ, SEADEPLOY_WORKERS="2")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        def workers():
            return [c for c in _children(proc.pid)
                    if "spawn_main" in Path(f"/proc/{c}/cmdline").read_bytes().decode(errors="replace")]
        assert _wait_for(lambda: len(workers()) == 2 or proc.poll() is not None, 120.0)
        assert proc.poll() is None, "the mission ended before it could be interrupted"
        running = workers()
        time.sleep(1.0)  # the workers are inside their membrane runs
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
        waited_s = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143, err
    assert "error: terminated (SIGTERM)" in err and "Traceback" not in err
    assert not any(_alive(c) for c in running)
    assert sorted(os.listdir(out)) == []
    # a 14 mm membrane run here takes ~10 s: the parent did not wait for its workers' runs
    assert waited_s < 8.0, f"took {waited_s:.1f} s to stop"


def test_stop_signals_raise_an_interrupt_and_an_ignored_one_stays_ignored():
    """Inside a command SIGTERM and SIGHUP raise ``Terminated`` (a KeyboardInterrupt, so every
    interrupt's clean-up runs); a signal ignored by the caller (``nohup``) stays ignored; the
    handlers before are restored afterwards."""
    from seadeploy.cli import Terminated, _stop_signals_interrupt

    before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGHUP)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        with pytest.raises(Terminated) as e, _stop_signals_interrupt():
            os.kill(os.getpid(), sig)
            time.sleep(1.0)  # the handler runs at the next bytecode
        assert e.value.signum == sig and isinstance(e.value, KeyboardInterrupt)
    assert (signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGHUP)) == before
    previous = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        with _stop_signals_interrupt():
            assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
            os.kill(os.getpid(), signal.SIGHUP)  # ignored: nothing happens
            time.sleep(0.1)
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGHUP, previous)


_KILLED_WRITER = """
import os, signal, sys
from seadeploy.io import temp_file_beside
for target in sys.argv[1:]:
    fd, name = temp_file_beside(target)
    os.write(fd, b"half a file")
print(os.getpid(), flush=True)
os.kill(os.getpid(), signal.SIGKILL)
"""


def test_a_killed_process_s_temp_files_go_at_the_next_write_to_their_target(tmp_path):
    """SIGKILL leaves a writer no chance to remove its temp file; the next write to the same
    target (results JSON, recording) removes it. A live process's, another host's and another
    target's temp files stay."""
    import socket

    from seadeploy.io import write_json_atomic
    from seadeploy.record.rerun_recorder import RecorderRerun, read_rrd_info

    res, rrd = tmp_path / "r.json", tmp_path / "m.rrd"
    p = subprocess.run([sys.executable, "-c", _KILLED_WRITER, str(res), str(rrd)], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == -signal.SIGKILL
    dead = int(p.stdout)
    host = socket.gethostname()
    left = sorted(q.name for q in tmp_path.iterdir())
    assert [n.split(".")[:3] for n in left] == [["", "m", "rrd"], ["", "r", "json"]]
    assert all(f".{host}.{dead}." in n for n in left)
    keep = [tmp_path / f".r.json.{host}.{os.getpid()}.abcdefgh.part",  # a live process
            tmp_path / f".r.json.other-node.{dead}.abcdefgh.part",  # another host (shared file system)
            tmp_path / f".x.json.{host}.{dead}.abcdefgh.part"]  # another target
    for q in keep:
        q.write_text("")
    write_json_atomic(res, {"a": 1})
    assert sorted(q.name for q in tmp_path.iterdir()) == sorted([left[0], "r.json"] + [q.name for q in keep])
    with RecorderRerun(rrd) as rec:
        rec.scalar("plots/x", 1.0)
    assert read_rrd_info(rrd) is not None
    assert sorted(q.name for q in tmp_path.iterdir()) == sorted(["m.rrd", "r.json"] + [q.name for q in keep])
