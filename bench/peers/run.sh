#!/usr/bin/env bash
# Re-times the peers of docs/performance.md side by side with lacs (opt-in: not part of the
# test suite or CI).
#
#   bench/peers/run.sh [--install] [--reps N] [--only aba,ship,sine,dde,hopf] [--out DIR]
#
# Peers: Pinocchio and SciPy from PyPI (`pip install pin scipy`), GNU Octave from Debian
# (`apt-get install -y octave`) running DDE-BIFTOOL, whose checkout (the DDE-BifTool/DDE-Biftool
# repository on GitHub: the directory holding ddebiftool/ and ddebiftool_utilities/) is given by
# the environment variable DDE_BIFTOOL_DIR. With --install, missing Python packages and Octave
# are installed; without it, a missing tool stops the script with a message saying how to get it.
# Ours: target/release/lacs and the examples aba_timing (lacs-multibody) and dde_roots (lacs-lti),
# built here with --release.
#
# Each of the N repetitions (default 3) runs every workload's peer and ours back to back,
# alternating which goes first, and records CPU time (user + sys) and wall time and the load
# average; the table in OUT/table.md (default out/peers) holds the median CPU times, and
# OUT/results.json everything (step counts, the agreement of the trajectories and roots, versions).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
install=0
args=()
only="aba,ship,sine,dde,hopf"
while [ $# -gt 0 ]; do
  case "$1" in
    --install) install=1 ;;
    --reps|--out|--only|--aba-calls|--dde-reps)
      [ $# -ge 2 ] || { echo "run.sh: $1 needs a value" >&2; exit 2; }
      [ "$1" = --only ] && only="$2"
      args+=("$1" "$2"); shift ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
wants() { case ",$only," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }

need_python=0; need_octave=0
{ wants aba || wants ship; } && need_python=1
{ wants dde || wants hopf; } && need_octave=1

if [ $need_python = 1 ] && ! python3 -c 'import pinocchio, scipy' 2>/dev/null; then
  if [ $install = 1 ]; then
    python3 -m pip install pin scipy
  else
    echo "run.sh: Pinocchio and SciPy are missing: python3 -m pip install pin scipy (or run with --install)" >&2
    exit 2
  fi
fi
if [ $need_octave = 1 ]; then
  if ! command -v octave >/dev/null; then
    if [ $install = 1 ]; then
      apt-get install -y octave
    else
      echo "run.sh: GNU Octave is missing: apt-get install -y octave (or run with --install)" >&2
      exit 2
    fi
  fi
  if [ -z "${DDE_BIFTOOL_DIR:-}" ] || [ ! -f "$DDE_BIFTOOL_DIR/ddebiftool/p_stabil.m" ]; then
    echo "run.sh: set DDE_BIFTOOL_DIR to a checkout of https://github.com/DDE-BifTool/DDE-Biftool (the directory holding ddebiftool/); got '${DDE_BIFTOOL_DIR:-}'" >&2
    exit 2
  fi
fi

cd "$root"
cargo build --release -p lacs-cli
cargo build --release -p lacs-multibody --example aba_timing
cargo build --release -p lacs-lti --example dde_roots
{
  echo "machine: $(nproc) cores, $(uname -srm)"
  echo "lacs: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown), $(rustc --version)"
  if [ $need_python = 1 ]; then
    python3 -c 'import sys, scipy, pinocchio; print("python", sys.version.split()[0], "scipy", scipy.__version__, "pinocchio", pinocchio.__version__)'
  fi
  if [ $need_octave = 1 ]; then
    octave --version 2>/dev/null | head -n 1
    echo "DDE-BIFTOOL: $(git -C "$DDE_BIFTOOL_DIR" log -1 --format='%h %cs' 2>/dev/null || echo "$DDE_BIFTOOL_DIR")"
  fi
} >&2
exec python3 "$here/table.py" "${args[@]}"
