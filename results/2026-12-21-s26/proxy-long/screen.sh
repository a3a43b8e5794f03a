#!/bin/sh
# Screens runs/mpr_proxy_long's policies on seed 1 as training saves them (run from the repository root).
ACTING="--executor contact_standoff_m=0.023" OUT=results/2026-12-21-s26/proxy-long \
  tools/screen_as_saved.sh multi-push-fixed,multi-push-random mpr_proxy_long runs/mpr_proxy_long "$@"
