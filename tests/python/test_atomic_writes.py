# SPDX-License-Identifier: MIT
"""The paper outputs are written atomically: `jointbench figures DIR` killed (SIGKILL) in the
middle of writing a table or a figure leaves every previous file of DIR/tables and DIR/figures
byte for byte.

The kill is placed by libjb_write_stall.so (tests/support/write_stall.cc, preloaded): the first
write() into the watched folder writes half of its bytes and stops there; the test waits for
that event (a marker file), then kills the writer's whole process group (jointbench, /bin/sh,
python3 and its pool workers). No timing is involved. A writer that wrote its destination in
place would leave it truncated or cut: the control test shows that this harness sees exactly
that. `path --csv` and `merge` are tested the same way in tests/bench/cli/atomic_write_test.cc.

Run by ctest (test `python.atomic_writes`, with JB_BINARY and JB_WRITE_STALL set).
"""
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("JB_BINARY", os.path.join(ROOT, "build", "jointbench"))
STALL = os.environ.get("JB_WRITE_STALL", os.path.join(ROOT, "build", "libjb_write_stall.so"))
FIXTURE = os.path.join(ROOT, "tests", "fixtures", "results-small", "runs.csv")


def snapshot(folder):
    """{name: bytes} of the files in folder."""
    return {n: open(os.path.join(folder, n), "rb").read() for n in sorted(os.listdir(folder))}


def kill_in_first_write(argv, watched, marker):
    """Runs argv until it is inside its first write under `watched`, then SIGKILLs its group.

    Returns the wait status of argv's process (-9: killed there)."""
    env = dict(os.environ, LD_PRELOAD=STALL, JB_STALL_PATH=watched, JB_STALL_LINES="0",
               JB_STALL_MARKER=marker)
    if os.path.exists(marker):
        os.remove(marker)
    p = subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    try:
        # Ends at the marker (the write is stalled) or at the process's end; the deadline is
        # reached only by a hung writer.
        deadline = time.monotonic() + 280
        while not os.path.exists(marker):
            assert p.poll() is None, f"{argv[:2]} exited {p.returncode} before writing {watched}"
            assert time.monotonic() < deadline, f"{argv[:2]}: no write into {watched} in 280 s"
            time.sleep(0.01)
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait()
    return p.returncode


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """The committed fixture's runs.csv with its tables and figures, written once whole."""
    out = tmp_path_factory.mktemp("results")
    shutil.copy(FIXTURE, out / "runs.csv")
    # paper/ reads the orders and cheapest runs from summary.json, written beside runs.csv.
    shutil.copy(os.path.join(os.path.dirname(FIXTURE), "summary.json"), out / "summary.json")
    p = subprocess.run([BINARY, "figures", str(out)], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    return out


@pytest.mark.parametrize("folder", ["tables", "figures"])
def test_figures_killed_mid_write_leave_the_previous_files(results, folder):
    watched = results / folder
    before = snapshot(watched)
    assert before and all(before.values()), "the first run wrote nothing"
    status = kill_in_first_write([BINARY, "figures", str(results)], str(watched) + "/",
                                 str(results / f"{folder}.stalled"))
    assert status == -signal.SIGKILL
    after = snapshot(watched)
    changed = [n for n in before if after.get(n) != before[n]]
    assert not changed, f"previous files changed (written in place): {changed}"
    leftovers = set(after) - set(before)  # the temporary file the killed write went to
    assert leftovers, "the killed write did not go to a new (temporary) file"


def test_control_an_in_place_writer_killed_mid_write_is_seen(tmp_path):
    """Without this, the test above could pass for a harness that never kills mid-write."""
    dest = tmp_path / "out" / "figure.pdf"
    dest.parent.mkdir()
    dest.write_bytes(b"previous")
    data = b"%PDF new contents 0123456789"
    code = f"open({str(dest)!r}, 'wb').write({data!r})"
    status = kill_in_first_write([sys.executable, "-c", code], str(dest.parent) + "/",
                                 str(tmp_path / "stalled"))
    assert status == -signal.SIGKILL
    assert dest.read_bytes() == data[:len(data) // 2]  # cut in the middle of its write
