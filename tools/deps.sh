#!/bin/sh
# Install the Debian packages gearscope needs to build, test and render.
# Does nothing when every package is present; otherwise installs the missing
# ones with apt-get, as root or through sudo, and fails with a clear message
# when it cannot.  python3-numpy/scipy run the Python twin of the dynamic
# model, which make check uses as an independent reference; tmux drives the
# dashboard in its tests (tests/tui.exp); valgrind runs make check-valgrind
# in CI; util-linux gives setpriv (a test as nobody) and prlimit (a
# file-size limit), mount gives the small tmpfs of tests/faults2.exp;
# parallel, slurmctld, slurmd, slurm-client and munge are the sweep engines
# tests/sweep.exp runs (a single-node Slurm it starts and stops itself).
set -u

pkgs="gcc make pkg-config libgsl-dev libfftw3-dev libreadline-dev libncurses-dev
      libmatio-dev libsndfile1-dev zlib1g-dev
      gnuplot-nox expect tmux man-db groff-base python3-numpy python3-scipy bc
      valgrind util-linux mount
      parallel slurmctld slurmd slurm-client munge"

missing=""
for p in $pkgs; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)
    case "$status" in
        *"install ok installed"*) ;;
        *) missing="$missing $p" ;;
    esac
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
    as_root=""
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    as_root="sudo -n"
else
    echo "tools/deps.sh: missing Debian packages:$missing" >&2
    echo "tools/deps.sh: run as root, or with sudo, or install them: apt-get install$missing" >&2
    exit 1
fi

echo "tools/deps.sh: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
if ! $as_root apt-get install -y -q --no-install-recommends $missing >/dev/null 2>&1; then
    # The package lists may be missing or stale on a new machine: refresh once.
    $as_root apt-get update -q >/dev/null 2>&1
    if ! $as_root apt-get install -y -q --no-install-recommends $missing; then
        echo "tools/deps.sh: apt-get could not install:$missing" >&2
        exit 1
    fi
fi
exit 0
