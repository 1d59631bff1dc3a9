"""`sph bench --json` reports the contract's fields (speed itself is measured, never asserted here)."""
import json
import subprocess
import sys


def test_bench_json_fields():
    r = subprocess.run([sys.executable, "-m", "sph", "bench", "--particles", "3000", "--steps", "3", "--json"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    for key in ("case", "backend", "threads", "particles", "steps", "particle_steps_per_s", "interactions_per_s",
                "compile_s", "bytes_per_particle", "split"):
        assert key in out
    assert set(out["split"]) == {"neighbours", "density", "forces", "integrate", "checks", "output"}
    assert out["particle_steps_per_s"] > 0 and 2000 < out["particles"] < 4500
