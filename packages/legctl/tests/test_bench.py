"""`python -m legctl bench`: every timing is measured (finite, positive) and the JSON names the machine."""

import json
import math

from legctl.bench import main, run_benchmarks


def test_bench_measures_every_kernel_it_names(urdf_path, capsys):
    result = run_benchmarks(str(urdf_path), n=6)
    timings = {k: v for k, v in result.items() if k.endswith("_us")}
    assert {"proxy_tick_us", "proxy_phase_us", "controller_step_us", "ik_reachable_us"} <= set(timings)
    assert all(math.isfinite(v) and v > 0 for v in timings.values())
    assert result["proxy_phase_us"] < result["proxy_tick_us"]  # the phase is part of a tick
    # the crouched reachability test reaches more of its contacts than the level one (what it costs is the
    # bench's figure to record, not this test's to compare: the two differ by less than a loaded machine's noise)
    counts = result["reachable_contacts_16_counts"]
    assert 0 < counts["level"] < counts["crouch"] < 16
    for solve in result["mpc_solve_ms"].values():
        assert solve["median"] > 0 and solve["n_variables"] > 0
    assert main(["bench", "--json", "--urdf", str(urdf_path), "-n", "6"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["machine"]["cpus"] >= 1
