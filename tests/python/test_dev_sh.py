"""`./dev.sh python`: the script runs in the caller's folder and its stdout is its own (CTest gives
the build folder, its build type and warning setting, and the TMPDIR the folder was configured
with, so the configure and build dev.sh runs first change nothing)."""
import os
import subprocess

import pytest

DEV_SH = os.environ.get("SEATBENCH_DEV_SH", "")


@pytest.mark.skipif(not DEV_SH, reason="SEATBENCH_DEV_SH (set by CTest) names the repository's dev.sh")
def test_dev_sh_python_runs_a_relative_script_in_the_callers_folder(tmp_path):
    work = tmp_path / "elsewhere"
    (work / "scripts").mkdir(parents=True)
    (work / "scripts" / "probe.py").write_text(
        "import os, sys, seatbench\n"
        "os.makedirs(sys.argv[2], exist_ok=True)\n"
        "open(os.path.join(sys.argv[2], 'wrote.txt'), 'w').write('x')\n"
        "print('cwd', os.getcwd())\n"
        "print('presets', 'seat' in seatbench.presets())\n")
    env = dict(os.environ)
    env["TMPDIR"] = os.environ.get("SEATBENCH_CONFIGURED_TMPDIR", env.get("TMPDIR", ""))
    done = subprocess.run([DEV_SH, "python", "scripts/probe.py", "--out", "out"], cwd=work, env=env,
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    # the script's lines and nothing else: the build's go to stderr
    assert done.stdout == f"cwd {work}\npresets True\n"
    assert (work / "out" / "wrote.txt").read_text() == "x"
    assert not os.path.exists(os.path.join(os.path.dirname(DEV_SH), "out", "wrote.txt"))
