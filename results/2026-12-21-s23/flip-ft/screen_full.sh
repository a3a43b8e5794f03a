#!/bin/sh
# Session 22's flip screen (its flip-ft/screen_full.sh), writing its JSON into this folder:
#   results/2026-12-21-s23/flip-ft/screen_full.sh NAME [PT]   (no PT: the bundled policy)
OUT=$(dirname "$0") exec "$(dirname "$0")/../../2026-12-21-s22/flip-ft/screen_full.sh" "$@"
