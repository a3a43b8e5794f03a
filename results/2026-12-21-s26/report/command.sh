#!/bin/sh
# Regenerates the full table with session 25's inputs (results/2026-12-21-s25/report/command.sh) and legmanip 0.1.24's
# labels: a row measured with an earlier file of a bundled name now says which file it acted with, or that it does not
# record it. No row was added or dropped.
set -e
OUT=${OUT:-results/2026-12-21-s26/report} sh results/2026-12-21-s25/report/command.sh
