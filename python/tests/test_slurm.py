"""examples/slurm/sweep.sh run locally with fake array indices, then merged: equal to one sweep."""

import os
import subprocess

GRID = "--param gamma=1e3..1e5:log:3 --param bandwidth=10,20 --metric max-u --metric rmsd --horizon 1"


def test_job_array_script_shards_and_merge_equal_the_unsharded_sweep(root, cli, run_cli, tmp_path):
    script = root / "examples" / "slurm" / "sweep.sh"
    env = dict(os.environ, LACS=cli, SCENARIO="ch4-3d", OUT=str(tmp_path / "array"), SWEEP_ARGS=GRID)
    count = 3
    for i in range(count):
        task = dict(env, SLURM_ARRAY_TASK_ID=str(i), SLURM_ARRAY_TASK_COUNT=str(count),
                    SLURM_CPUS_PER_TASK="1")
        p = subprocess.run(["bash", str(script)], env=task, capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        assert (tmp_path / "array" / f"shard-{i}" / "results.csv").exists()
    p = subprocess.run(["bash", str(script), "merge"], env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    run_cli("sweep", "ch4-3d", *GRID.split(), "--out", tmp_path / "whole", "--quiet")
    for f in ["results.csv", "results.json"]:
        assert (tmp_path / "array" / "merged" / f).read_bytes() == (tmp_path / "whole" / f).read_bytes(), f
    # a shard holds only its own points
    shard1 = (tmp_path / "array" / "shard-1" / "results.csv").read_text().splitlines()[1:]
    assert [int(l.split(",")[0]) for l in shard1] == [1, 4]


def test_outside_an_array_the_script_refuses(root, cli, tmp_path):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SLURM_", "PBS_"))}
    env.update(LACS=cli, OUT=str(tmp_path / "x"))
    p = subprocess.run(["bash", str(root / "examples" / "slurm" / "sweep.sh")], env=env,
                       capture_output=True, text=True)
    assert p.returncode == 2 and "job array" in p.stderr
