#!/bin/sh
# short-ft/screen_full.sh, writing its JSON into this folder:
#   TASK=multi-push-fixed results/2026-12-21-s23/flat-ft/screen_full.sh NAME [PT]
OUT=$(dirname "$0") exec "$(dirname "$0")/../short-ft/screen_full.sh" "$@"
