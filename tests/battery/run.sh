#!/bin/sh
# The reduced adversarial battery (tests/battery/battery.c): the designs of
# every optimiser at a few systems, the machine foundation of issue 20
# among them, each against a dense exact sweep.  `make battery` runs all.
BUILD=${1:-build}
exec "$BUILD/ftmd-battery" --reduced
