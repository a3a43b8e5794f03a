"""`legmanip report`: eval JSON files become a table (Markdown) and a bar plot of success by task and method."""

from __future__ import annotations

import argparse
import functools
import json
import math
import re
from collections import defaultdict
from pathlib import Path

from legmanip.methods import METHODS, RANKED_METHODS
from legmanip.tasks import TASK_NAMES

METHOD_ORDER = METHODS
#: The paper's comparison: every task under every method in both simulators. Left-leg-only is the leg-selection
#: ablation, evaluated with lateral object offsets, so it is not a column here.
COVERAGE_METHODS = ("ours", "random-location", "flow", "planning")
COVERAGE_SIMS = ("mujoco", "pybullet")


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Returns the 95 % Wilson score interval of a success rate (robust at 0 % and 100 %)."""
    if n <= 0:
        raise ValueError("a success rate needs at least one episode")
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def load_results(paths: list[Path]) -> list[dict]:
    """Returns the eval results in the given JSON files or directories of them."""
    results = []
    for path in paths:
        files = sorted(path.glob("*.json")) if path.is_dir() else [path]
        for file in files:
            data = json.loads(file.read_text())
            if not {"task", "method", "success_rate", "episodes"} <= set(data):
                continue  # not an eval result
            results.append(data)
    if not results:
        raise ValueError(f"no eval results found in {[str(p) for p in paths]}")
    return results


def method_label(result: dict) -> str:
    """Returns the method name, marked where the policy acted without the reachability filter it defaults to
    (results written before the filter existed carry no `reach_filter` key and are marked too), and tagged with
    the checkpoint where it was not the bundled policy, with the tip shield, the reach mask or a plugged-in map
    constraint where it acted under one, with the candidate ranker where one chose (`legmanip eval --rerank`), where it
    walked closer to out-of-reach contacts (`legmanip eval --walk-closer`), as a
    privileged lookahead where it was one (`legmanip lookahead`), with
    the pose source where the goal flow came from the camera (`legmanip eval --pose-source`) and with the executor
    settings the run overrode. A bundled policy's tag notes an earlier file of its name (earlier_file_note): a name
    can hold another policy in a later release."""
    label = result["method"]
    if result["method"] in RANKED_METHODS and not result.get("reach_filter", False):
        label += " (no reach filter)"
    if result.get("tip_shield"):  # acted under legmanip.tip_shield.TipShield (`legmanip eval --tip-shield`)
        label += " (tip shield)"
    if result.get("reach_mask"):  # ranked under legmanip.reach_map.ReachMasked (`legmanip eval --reach-mask`)
        label += " (reach mask)"
    if result.get("map_constraint"):  # ranked under a plugged-in constraint (`legmanip eval --map-constraint`)
        label += f" (constraint {result['map_constraint']['spec']})"
    if result.get("rerank"):  # `legmanip eval --rerank`: a learned ranker chose among the policy's candidates
        gate = result["rerank"].get("gate_cm", 0)
        label += f" (reranked {Path(result['rerank']['ranker_file']).stem}" + (f", gate {gate:g} cm)" if gate else ")")
    if result.get("walk_closer"):  # `legmanip eval --walk-closer`: walked closer where the contact was out of reach
        # heading along the object's way to its goal (`--walk-heading goal`, the default since legmanip 0.1.42)
        # and re-centring the object before a push (`--recentre-m`; the bundled flip policy's default since 0.1.43)
        recentre = f", re-centring at {100 * result['recentre_m']:g} cm" if result.get("recentre_m") else ""
        label += (" (walks closer, facing the goal" if result.get("walk_heading") == "goal" else " (walks closer"
                  ) + recentre + ")"
    if result.get("lookahead"):  # `legmanip lookahead`: candidates tried in copies of the simulator
        penalty = result["lookahead"].get("flip_penalty_m") or 0.0
        label += (f" (privileged one-step lookahead, {result['lookahead']['pairs']} pairs"
                  + (f", flip penalty {100 * penalty:g} cm)" if penalty else ")"))
    if result.get("pose_source", "ground_truth") != "ground_truth":  # goal flow from the camera, not the simulator
        label += f" (pose: {result['pose_source']})"
    if result.get("executor_overrides"):
        label += " (" + ", ".join(f"{name}={value:g}" if isinstance(value, (int, float)) else f"{name}={value}"
                                  for name, value in sorted(result["executor_overrides"].items())) + ")"
    if result.get("checkpoint"):
        tag = checkpoint_tag(result["checkpoint"])
        if Path(result["checkpoint"]).parent.name == "checkpoints":  # a bundled file, named by its path
            tag += earlier_file_note(tag, result)
        label += f" [{tag}]"
    elif result.get("bundled_checkpoint"):
        name = Path(result["bundled_checkpoint"]).stem
        note = earlier_file_note(name, result)
        if note:
            label += f" [{name}{note}]"
        elif name.count("__") == 2:  # a bundled variant, e.g. task__ours__lateral.pt
            label += f" [{name.split('__')[2]}]"
    return label


#: Every file each bundled checkpoint name has held (`checkpoints/history.json`).
HISTORY_PATH = Path(__file__).parent / "checkpoints" / "history.json"
#: The first legmanip version whose eval results record their versions; older ones record none.
FIRST_VERSIONED = (0, 1, 10)


def _version_key(version: str) -> tuple[int, ...]:
    """Returns a version's numbers, (0, 1, 24) for "0.1.24", for ordering."""
    return tuple(int(part) for part in re.findall(r"\d+", version))


def bundled_history() -> dict[str, list[dict]]:
    """Returns, per bundled checkpoint name, every file it has held, oldest first: {"sha256", "legmanip"} with the
    legmanip version of the tree that first held it."""
    return _read_history(HISTORY_PATH)


@functools.lru_cache(maxsize=4)
def _read_history(path: Path) -> dict[str, list[dict]]:
    # read once per report: every row's label asks
    return json.loads(path.read_text())["files"]


def file_of_result(name: str, result: dict, history: dict[str, list[dict]]) -> str | None:
    """Returns the sha256 of the file a result acted with under bundled name `name`: the one it records, else the
    only file the name held at the result's legmanip version (a result older than legmanip 0.1.10 records no
    version: the only file the name held before it), else None."""
    if result.get("checkpoint_sha256"):
        return result["checkpoint_sha256"]
    entries = history.get(name, [])
    version = result.get("versions", {}).get("legmanip")
    if version:
        held = [e for e in entries if _version_key(e["legmanip"]) <= _version_key(version)]
        return held[-1]["sha256"] if held else None
    before = [e for e in entries if _version_key(e["legmanip"]) < FIRST_VERSIONED]
    return before[0]["sha256"] if len(before) == 1 else None


def earlier_file_note(name: str, result: dict) -> str:
    """Returns "" where a result acted with the file that bundled name `name` holds now (or the name has held only
    one); else " of legmanip V" (the version that first held the file it acted with), with ", now NAME2" where
    that file ships under another name, or ", file not recorded" where the result cannot tell which file it was."""
    history = bundled_history()
    entries = history.get(name, [])
    if not entries:
        return ""
    sha = file_of_result(name, result, history)
    if sha is None:
        return ", file not recorded" if len(entries) > 1 else ""
    if sha == entries[-1]["sha256"]:
        return ""
    first = next((e["legmanip"] for e in entries if e["sha256"] == sha), None)
    note = f" of legmanip {first}" if first else f" (sha256 {sha[:8]})"
    now = next((other for other, files in history.items() if other != name and files[-1]["sha256"] == sha), None)
    return note + (f", now {now}" if now else "")


def checkpoint_tag(path: str) -> str:
    """Returns a short name for a checkpoint: its file stem, or its run directory for a run's `policy.pt`."""
    path = Path(path)
    if path.stem != "policy":
        return path.stem
    run = path.parent.parent if path.parent.name == "checkpoint" else path.parent
    return run.name or path.stem


def task_label(result: dict) -> str:
    """Returns the task name, with the leg-selection ablation's lateral object offset (cm), the object
    directory that replaced the standard set (`legmanip eval --objects`) and the task settings the run changed
    (`legmanip eval --task-set`) where any were set, and a start phase in which another method acted first
    (`legmanip eval --start-phase`)."""
    label = result["task"]
    offset = result.get("lateral_offset_m")
    if offset:
        lo, hi = (100 * float(v) for v in offset)
        label += f" (lateral {lo:+.0f} to {hi:+.0f} cm)"
    if result.get("objects_dir"):
        label += f" (objects: {result['objects_dir']})"
    if result.get("task_overrides"):
        settings = {name: value if isinstance(value, list) else [value]
                    for name, value in result["task_overrides"].items()}
        label += " (" + ", ".join(f"{name}=" + ",".join(f"{v:g}" for v in values)
                                  for name, values in sorted(settings.items())) + ")"
    if result.get("start_phase") == "planning-flip":
        label += " (planning flips first)"
    elif result.get("start_phase") == "policy-flip":
        label += f" (flip policy {Path(result.get('start_checkpoint') or '?').name} first)"
    return label


def controller_version(result: dict) -> str:
    """Returns the legctl version a result was measured with. Results from before legmanip 0.1.10 do not record
    it; they ran legctl 0.1.3 or earlier, whose manipulation approach is the straight one."""
    return result.get("versions", {}).get("legctl", "≤ 0.1.3")


def markdown_table(results: list[dict]) -> str:
    """Returns a Markdown table: one row per (task, sim, fidelity, method) with success and 95 % interval."""
    rows = sorted(results, key=lambda r: (task_label(r), r.get("sim", ""), r.get("fidelity", ""),
                                          _method_rank(r["method"]), method_label(r)))
    lines = [
        "| task | sim | fidelity | method | episodes | success | 95 % CI | mean final flow (m) | falls | unreachable "
        "| legctl |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lo, hi = r.get("ci95", (float("nan"), float("nan")))
        lines.append(
            f"| {task_label(r)} | {r.get('sim', '')} | {r.get('fidelity', '')} | {method_label(r)} | {r['episodes']} | "
            f"{100 * r['success_rate']:.1f} % | {100 * lo:.0f}–{100 * hi:.0f} % | "
            f"{r.get('mean_final_flow_m', float('nan')):.3f} | {r.get('falls', 0)} | {r.get('unreachable', 0)} | "
            f"{controller_version(r)} |")
    return "\n".join(lines) + "\n"


def coverage(results: list[dict], walking: bool = True) -> dict[tuple[str, str, str], list[dict]]:
    """Returns the full-fidelity rows of each (task, sim, method) cell of the paper's comparison; a cell with no
    row maps to []. Left out: lateral-offset ablations, multi-object rows not on the held-out objects, and rows on
    another object directory or with changed task settings (they are not the paper's task), rows with a start
    phase (another method acted first), rows whose goal flow came from the camera (the paper's simulation
    results use the simulator's poses), and the rows of the other acting mode: the comparison keeps one, with
    `walking` (the default, as `legmanip eval`'s at full fidelity since legmanip 0.1.41) the rows that walked
    closer, else those that held their place (`eval --no-walk-closer`, and every row before 0.1.39)."""
    cells: dict[tuple[str, str, str], list[dict]] = {
        (task, sim, method): [] for task in TASK_NAMES for sim in COVERAGE_SIMS for method in COVERAGE_METHODS}
    for r in results:
        key = (r["task"], r.get("sim", "mujoco"), r["method"])
        held_out = not r["task"].startswith("multi-") or r.get("split") == "test"
        standard_task = not (r.get("lateral_offset_m") or r.get("objects_dir") or r.get("task_overrides")
                             or r.get("start_phase") or r.get("pose_source", "ground_truth") != "ground_truth"
                             or bool(r.get("walk_closer")) != walking)
        if key in cells and r.get("fidelity", "full") == "full" and standard_task and held_out:
            cells[key].append(r)
    return cells


def _version_note(result: dict) -> str:
    """Returns " (legctl V)" for a result that records its versions (legmanip >= 0.1.10), else ""."""
    return f" (legctl {result['versions']['legctl']})" if "legctl" in result.get("versions", {}) else ""


def coverage_table(results: list[dict], walking: bool = True) -> str:
    """Returns a Markdown matrix of the comparison's cells: each cell's full-fidelity success rates (policy tag in
    brackets where it was not the bundled policy; the legctl version where the result records it), or "missing";
    then the list of missing cells. `walking`: the comparison of the rows that walked closer (coverage)."""
    cells = coverage(results, walking)
    lines = ["| task | sim | " + " | ".join(COVERAGE_METHODS) + " |", "|---|---|" + "---|" * len(COVERAGE_METHODS)]
    for task in TASK_NAMES:
        for sim in COVERAGE_SIMS:
            entries = []
            for method in COVERAGE_METHODS:
                rows = sorted(cells[task, sim, method], key=method_label)
                entries.append("; ".join(
                    f"{100 * r['success_rate']:.1f} %{method_label(r)[len(method):]}{_version_note(r)}" for r in rows)
                    or "missing")
            lines.append(f"| {task} | {sim} | " + " | ".join(entries) + " |")
    missing = [key for key, rows in cells.items() if not rows]
    lines.append("")
    lines.append(f"Missing cells: {len(missing)} of {len(cells)}" + (":" if missing else "."))
    lines.extend(f"- {task}, {sim}, {method}" for task, sim, method in missing)
    return "\n".join(lines) + "\n"


def per_object(result: dict) -> dict[str, tuple[int, int]]:
    """Returns {object name: (successes, episodes)} from a result's `per_episode` records ({} where it has none)."""
    counts: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for episode in result.get("per_episode", ()):
        counts[episode["object"]][0] += int(bool(episode["success"]))
        counts[episode["object"]][1] += 1
    return {name: (wins, n) for name, (wins, n) in counts.items()}


def per_object_tables(results: list[dict]) -> str:
    """Returns, for each multi-object (task, sim, fidelity), a Markdown table of successes by object (rows) and
    method (columns), from the results that record their episodes; "" where there are none.

    The mean success of a multi-object row hides which objects fail; this shows whether a method misses on
    every object or on a few, and how many episodes each object had (objects are drawn with replacement). The
    last column is the tipping margin each object of legsim's multi set rests with
    (:func:`legsim.objects.resting_tip_margin`): the objects a push rolls over are those with little. Results on
    another object directory (`objects_dir`) get their own tables, without margins."""
    groups: dict[tuple[str, str, str], list[dict]] = defaultdict(list)
    for r in results:
        if r["task"].startswith("multi-") and r.get("per_episode"):
            groups[task_label(r) + (" (held-out objects)" if r.get("split") == "test" else ""),
                   r.get("sim", ""), r.get("fidelity", "")].append(r)
    sections = []
    standard = _multi_set_margins() if any(not r.get("objects_dir") for rows in groups.values() for r in rows) else {}
    for (task, sim, fidelity), rows in sorted(groups.items()):
        margins = {} if rows[0].get("objects_dir") else standard  # task_label keeps object directories apart
        rows = sorted(rows, key=lambda r: (_method_rank(r["method"]), method_label(r)))
        tallies = [per_object(r) for r in rows]
        names = sorted({name for tally in tallies for name in tally})
        lines = [f"### {task}, {sim}, {fidelity}", "",
                 "| object | " + " | ".join(method_label(r) for r in rows) + " | resting tip margin (cm) |",
                 "|---|" + "---|" * (len(rows) + 1)]
        for name in names:
            cells = [f"{tally[name][0]}/{tally[name][1]}" if name in tally else "–" for tally in tallies]
            margin = f"{100 * margins[name]:.2f}" if name in margins else "–"
            lines.append(f"| {name} | " + " | ".join(cells) + f" | {margin} |")
        sections.append("\n".join(lines) + "\n")
    return "\n".join(sections)


def _multi_set_margins() -> dict[str, float]:
    """Returns the resting tipping margin (m) of every object of legsim's multi set, by name."""
    from legsim.objects import object_set, resting_tip_margin

    return {obj.name: resting_tip_margin(obj) for obj in object_set("multi", "all")}


def _method_rank(method: str) -> int:
    return METHOD_ORDER.index(method) if method in METHOD_ORDER else len(METHOD_ORDER)


def _newest_first(result: dict) -> tuple:
    """Sort key: newer legmanip versions first, results that record none last."""
    version = result.get("versions", {}).get("legmanip")
    return (0, *(-part for part in _version_key(version))) if version else (1,)


def acts_with_shipped_file(result: dict) -> bool:
    """Returns whether a result acted with the file its bundled name ships now (the bundled policy of this release),
    as far as it tells (file_of_result, as the labels read it)."""
    name = Path(result.get("bundled_checkpoint") or "").stem
    history = bundled_history()
    return (name in history and not result.get("checkpoint")
            and file_of_result(name, result, history) == history[name][-1]["sha256"])


def plotted_rows(results: list[dict], walking: bool = True) -> dict[tuple[str, str, str], dict]:
    """Returns the row each (task, sim, method) cell of the comparison plots, for the cells with any row.

    ours: a row of the policy that ships now (acts_with_shipped_file), else of a bundled policy, else any. Every
    other method: a row acting with the same executor settings as that cell's ours row where one exists (like for
    like: the planner under the standoff the learned policy pushes with), else any. Ties go to rows behind the
    reachability filter, then to the newest legmanip version, then to more episodes. `walking`: among the rows that
    walked closer (coverage).
    """
    cells = coverage(results, walking)

    def best(rows: list[dict], *preferences) -> dict:
        return min(rows, key=lambda r: (*(not prefer(r) for prefer in preferences),
                                        r["method"] in RANKED_METHODS and not r.get("reach_filter", False),
                                        _newest_first(r), -r["episodes"]))

    chosen: dict[tuple[str, str, str], dict] = {}
    for (task, sim, method), rows in cells.items():
        if rows and method == "ours":
            chosen[task, sim, method] = best(rows, acts_with_shipped_file, lambda r: not r.get("checkpoint"))
    for (task, sim, method), rows in cells.items():
        if rows and method != "ours":
            ours = chosen.get((task, sim, "ours"))
            settings = (ours or {}).get("executor_overrides") or {}
            chosen[task, sim, method] = best(
                rows, lambda r, settings=settings: (r.get("executor_overrides") or {}) == settings)
    return chosen


def plotted_rows_table(results: list[dict], walking: bool = True) -> str:
    """Returns a Markdown list of the row behind each bar of the plot (plotted_rows(results, walking)), with its
    label."""
    lines = ["| task | sim | method | plotted row | success |", "|---|---|---|---|---|"]
    for (task, sim, method), r in sorted(plotted_rows(results, walking).items(),
                                         key=lambda item: (item[0][0], item[0][1], _method_rank(item[0][2]))):
        lines.append(f"| {task} | {sim} | {method} | {method_label(r)}{_version_note(r)} | "
                     f"{100 * r['success_rate']:.1f} % |")
    return "\n".join(lines) + "\n"


def bar_plot(results: list[dict], path: Path, walking: bool = True) -> Path:
    """Writes a grouped bar plot like the paper's Fig. 6: success rate at full fidelity by task (groups) and method
    (bars), one panel per simulator, one row per bar (plotted_rows(results, walking); the table lists them all)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    chosen = plotted_rows(results, walking)
    sims = [sim for sim in COVERAGE_SIMS if any(key[1] == sim for key in chosen)] or list(COVERAGE_SIMS[:1])
    width = 0.8 / len(COVERAGE_METHODS)
    fig, axes = plt.subplots(1, len(sims), figsize=(6.5 * len(sims) + 1.5, 4.2), squeeze=False, sharey=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, sim in zip(axes[0], sims, strict=True):
        for j, method in enumerate(COVERAGE_METHODS):
            xs, heights, errors = [], [], [[], []]
            for i, task in enumerate(TASK_NAMES):
                r = chosen.get((task, sim, method))
                if r is None:
                    continue
                lo, hi = r.get("ci95", (r["success_rate"], r["success_rate"]))
                xs.append(i + (j - (len(COVERAGE_METHODS) - 1) / 2) * width)
                heights.append(100 * r["success_rate"])
                errors[0].append(100 * (r["success_rate"] - lo))
                errors[1].append(100 * (hi - r["success_rate"]))
            ax.bar(xs, heights, width, yerr=errors, capsize=2, label=method, color=colours[j % len(colours)])
        ax.set_xticks(range(len(TASK_NAMES)), TASK_NAMES, rotation=20, ha="right")
        ax.set_ylim(0, 105)
        ax.set_title(f"{sim}, full fidelity, " + ("walks closer" if walking else "holds its place"))
        if not any(key[1] == sim for key in chosen):
            ax.text(0.5, 0.5, "no full-fidelity rows of the comparison", transform=ax.transAxes, ha="center")
    axes[0][0].set_ylabel("success rate (%), 95 % Wilson intervals")
    # Legend patches of their own: a panel where a method has no bar would give that method an empty handle, which
    # matplotlib draws in the default colour.
    handles = [Patch(color=colours[j % len(colours)], label=method) for j, method in enumerate(COVERAGE_METHODS)]
    axes[0][-1].legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    """Writes out/report.md and out/success_rates.png from eval JSON files."""
    parser = argparse.ArgumentParser(prog="legmanip report", description=__doc__)
    parser.add_argument("inputs", nargs="+", type=Path, help="eval JSON files or directories of them")
    parser.add_argument("--out", type=Path, default=Path("out"))
    parser.add_argument("--walking", action=argparse.BooleanOptionalAction, default=True,
                        help="compare (coverage, plotted rows, plot) the rows that walked closer, eval's default at "
                             "full fidelity (default), or with --no-walking those that held their place (eval "
                             "--no-walk-closer, and every row before legmanip 0.1.39); the full table lists every "
                             "row either way")
    args = parser.parse_args(argv)
    results = load_results(args.inputs)
    args.out.mkdir(parents=True, exist_ok=True)
    mode = ", rows that walk closer" if args.walking else ", rows that hold their place"
    table = (markdown_table(results) + f"\n## Coverage (full fidelity{mode})\n\n"
             + coverage_table(results, args.walking))
    table += f"\n## Plotted rows (success_rates.png{mode})\n\n" + plotted_rows_table(results, args.walking)
    objects = per_object_tables(results)
    if objects:
        table += "\n## Multi-object results by object (successes / episodes)\n\n" + objects
    (args.out / "report.md").write_text(table)
    plot = bar_plot(results, args.out / "success_rates.png", args.walking)
    print(table)
    print(f"wrote {args.out / 'report.md'} and {plot}")
    return 0
