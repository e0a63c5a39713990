#!/bin/sh
# Renders the whole gallery into gallery/out/ (see build.py): bash gallery/build.sh [--quick]
exec python3 "$(dirname "$0")/build.py" "$@"
