"""Runs step_trace_pose.py with a probe's patch applied first (a probe script that replaces legmanip.evaluate's
acting_stack, e.g. push-line/push_line.py):
  [MAX_OFFSET_M=...] python results/2026-12-24-s32/trace/trace_with_probe.py PROBE.py TASK EPISODES SEED > OUT.jsonl
"""
import pathlib
import runpy
import sys

probe, args = sys.argv[1], sys.argv[2:]
runpy.run_path(probe, run_name="probe")
sys.argv = ["step_trace_pose.py", *args]
runpy.run_path(str(pathlib.Path(__file__).with_name("step_trace_pose.py")), run_name="__main__")
