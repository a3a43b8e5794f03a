#!/bin/sh
# Session 22's multi screen (its full-ft/screen_full.sh: seed 1, the 2.3 cm standoff), writing its JSON into OUT
# (default this folder):
#   TASK=multi-push-fixed [OUT=DIR] results/2026-12-21-s23/short-ft/screen_full.sh NAME [PT]   (no PT: the bundled policy)
OUT=${OUT:-$(dirname "$0")} exec "$(dirname "$0")/../../2026-12-21-s22/full-ft/screen_full.sh" "$@"
