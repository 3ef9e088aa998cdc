#!/usr/bin/env bash
# run_peers.sh: the Xcos (Scilab) and GNU Octave versions of the peer workloads W1-W3 (see
# README.md here), next to piezosim-bench, with piezosim's speed-up against each peer.
#
#   tests/benchmarks/peers/run_peers.sh [BUILD_DIR] [--with-w2] [--w2-copies N]
#                                       [--bench-reps N] [--out DIR]
#
#   BUILD_DIR      piezosim build folder holding tests/piezosim-bench (default: build/release
#                  of this checkout)
#   --with-w2      also run W2 (W1 x 1000 over kp) in the peers: about 3 min for Octave and
#                  about 6 min for Xcos (two sweep variants)
#   --w2-copies N  W2 copies in the peers (default 1000; W2 times are compared per copy)
#   --bench-reps N repetitions of piezosim-bench (default 15)
#   --out DIR      keep the peers' traces and logs in DIR (default: a temporary folder, removed)
#
# What it does, one thing after another (never in parallel):
#   1. runs piezosim-bench and reads time_ms from its lines "W1 ", "W3 " and "W2 " (W2: per run);
#   2. for each installed peer (scilab-cli with the scicos libraries; octave-cli with the control
#      package) runs W1 and W3 as bench/peers/run_all.sh does (and W2 with --with-w2); each peer
#      times itself in process and prints the median of its repetitions;
#   3. checks every peer trace against common/golden.py (exact solutions; needs /usr/bin/python3
#      with numpy and scipy, otherwise the accuracy column says "not checked");
#   4. prints one table: workload, peer, peer time, piezosim time, speed-up = peer / piezosim,
#      peer accuracy (max deviation from the exact trace relative to its peak; W2: RMS(e)).
# A peer that is not installed gets one line saying how to install it. Exit status 0, or 2 when
# piezosim-bench is missing, or 1 (after the table) when piezosim-bench fails.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../../.." && pwd)"
PY=/usr/bin/python3

BUILD="" WITH_W2=0 W2_COPIES=1000 BENCH_REPS=15 KEEP=""
usage() { sed -n '2,26p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
while (($#)); do
  case "$1" in
    --with-w2) WITH_W2=1 ;;
    --w2-copies) W2_COPIES="${2:?--w2-copies needs a number}"; shift ;;
    --bench-reps) BENCH_REPS="${2:?--bench-reps needs a number}"; shift ;;
    --out) KEEP="${2:?--out needs a folder}"; shift ;;
    -h | --help) usage; exit 0 ;;
    -*) echo "run_peers: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) BUILD="$1" ;;
  esac
  shift
done
if ! [[ "$W2_COPIES" =~ ^[0-9]+$ ]] || ((W2_COPIES < 1 || W2_COPIES > 1000)); then
  echo "run_peers: --w2-copies must be 1..1000" >&2; exit 2
fi
BUILD="${BUILD:-$ROOT/build/release}"
BENCH="$BUILD/tests/piezosim-bench"
if [[ ! -x "$BENCH" ]]; then
  echo "run_peers: $BENCH not found; build it first:" >&2
  echo "  cmake --preset release && cmake --build --preset release --target piezosim-bench" >&2
  exit 2
fi

if [[ -n "$KEEP" ]]; then
  mkdir -p "$KEEP"; OUT="$(cd "$KEEP" && pwd)"
else
  OUT="$(mktemp -d "${TMPDIR:-/tmp}/piezosim-peers.XXXXXX")"
  trap 'rm -rf "$OUT"' EXIT
fi
RESULTS="$OUT/results.txt"; : >"$RESULTS"

# ---- 1. piezosim ---------------------------------------------------------------------------
echo "== piezosim-bench $BENCH_REPS ($BENCH)"
BENCH_RC=0
# line-buffered, so that the lines printed before a crash are kept
stdbuf -oL "$BENCH" "$BENCH_REPS" | tee "$OUT/piezosim-bench.txt" || BENCH_RC="${PIPESTATUS[0]}"
((BENCH_RC == 0)) || echo "run_peers: piezosim-bench failed (exit $BENCH_RC); its missing figures show as '-'"
pz_time() { # workload -> time_ms of the line starting with "<workload> ", or empty
  awk -v w="$1" '$1 == w { for (i = 2; i <= NF; i++) if ($i ~ /^time_ms=/) { sub(/^time_ms=/, "", $i); print $i; exit } }' \
    "$OUT/piezosim-bench.txt"
}
PZ_W1="$(pz_time W1)" PZ_W2="$(pz_time W2)" PZ_W3="$(pz_time W3)" PZ_W3X="$(pz_time W3-exact)"

# ---- accuracy checker ----------------------------------------------------------------------
CHECK=0
if [[ -x "$PY" ]] && "$PY" -c 'import numpy, scipy.linalg' 2>/dev/null; then
  CHECK=1
else
  echo "== accuracy check skipped: $PY with numpy and scipy not found (apt-get install -y python3-numpy python3-scipy)"
fi
declare -A ACC_CACHE=()
ACC=""
accuracy() { # workload csv -> ACC = max relative deviation from golden.py (cached per trace)
  local w="$1" csv="$2"
  ((CHECK)) || { ACC="not checked"; return; }
  if [[ -n "${ACC_CACHE[$csv]:-}" ]]; then ACC="${ACC_CACHE[$csv]}"; return; fi
  if [[ ! -s "$csv" ]]; then ACC="no trace"
  else
    ACC="$("$PY" "$HERE/common/golden.py" check "${w,,}" "$csv" 2>&1 | tee -a "$OUT/accuracy.txt" |
      sed -n 's/^ACC //p')"
    ACC="${ACC:-check failed}"
  fi
  ACC_CACHE[$csv]="$ACC"
}
GOLD_RMS=""
w2_accuracy() { # rms_first rms_last -> ACC = worst relative RMS(e) deviation at the sweep's ends
  ((CHECK)) || { ACC="not checked"; return; }
  if [[ -z "$GOLD_RMS" ]]; then
    GOLD_RMS="$("$PY" "$HERE/common/golden.py" rms 1e5 "$(awk -v n="$W2_COPIES" 'BEGIN { printf "%.17g", 1e5 + (n - 1) * 2e5 / 999 }')" | tr '\n' ' ')"
  fi
  ACC="$(awk -v a="$1" -v b="$2" -v g="$GOLD_RMS" 'BEGIN {
    split(g, r, " ");
    if (a + 0 == 0 || b + 0 == 0) { print "RMS(e) not read"; exit }
    da = (a - r[1]) / r[1]; db = (b - r[2]) / r[2]; if (da < 0) da = -da; if (db < 0) db = -db;
    d = (da > db ? da : db); if (d < 1e-9) print "RMS(e) < 1e-9"; else printf "RMS(e) %.1e\n", d }')"
}

# ---- 2. peers ------------------------------------------------------------------------------
run_peer() { # timeout_s label command... : runs one peer measurement, keeps its RESULT lines
  local tmo="$1" label="$2"; shift 2
  local log="$OUT/${label// /_}.log" rc=0 t0=$SECONDS
  printf '   %-40s' "$label"
  timeout "$tmo" "$@" >"$log" 2>&1 || rc=$?
  if ((rc == 0)) && grep -q '^RESULT ' "$log"; then
    grep '^RESULT ' "$log" >>"$RESULTS"
    echo " done ($((SECONDS - t0)) s)"
  else
    echo " FAILED (exit $rc, $((SECONDS - t0)) s); last lines of $log:"
    tail -n 5 "$log" | sed 's/^/      /'
    FAILED=1
  fi
}
FAILED=0
W2_NOTE=""
((WITH_W2)) || W2_NOTE="W2 not run in the peers (3-6 min per peer): pass --with-w2"

if command -v scilab-cli >/dev/null 2>&1; then
  echo "== Xcos ($(scilab-cli -version 2>/dev/null | head -n 1 || true))"
  SCI=(scilab-cli -nb -quit -f "$HERE/scilab/bench_xcos.sce")
  run_peer 900 "xcos W1" env PERF_W=w1 PERF_REPS=7 PERF_OUT="$OUT" "${SCI[@]}"
  for s in 0 4 1; do
    run_peer 900 "xcos W3 solver $s" env PERF_W=w3 PERF_SOLVER=$s PERF_REPS=7 PERF_OUT="$OUT" "${SCI[@]}"
  done
  ((WITH_W2)) && run_peer 3600 "xcos W2 x $W2_COPIES" env PERF_W=w2 PERF_NCOPY="$W2_COPIES" "${SCI[@]}"
  ((FAILED)) && echo "   (Xcos needs the scicos libraries of scilab-full-bin as well as scilab-cli)"
else
  echo "== Xcos: scilab-cli not installed; install it with: apt-get install -y scilab-cli scilab-full-bin"
fi

FAILED=0
if command -v octave-cli >/dev/null 2>&1; then
  if octave-cli -q -W --eval 'pkg load control' >/dev/null 2>&1; then
    echo "== Octave ($(octave-cli --version 2>/dev/null | head -n 1 || true), control $(octave-cli -q -W --eval 'p = pkg("describe", "control"); disp(p{1}.version)' 2>/dev/null || true))"
    OCT=(octave-cli -q -W "$HERE/octave/bench_octave.m")
    run_peer 900 "octave W1 lsim" "${OCT[@]}" w1 5 "$OUT"
    run_peer 900 "octave W1 filter" "${OCT[@]}" w1f 20 "$OUT"
    run_peer 900 "octave W3 lsim, ode45" "${OCT[@]}" w3 3 "$OUT"
    ((WITH_W2)) && run_peer 3600 "octave W2 x $W2_COPIES" env PERF_NCOPY="$W2_COPIES" "${OCT[@]}" w2
  else
    echo "== Octave: the control package does not load; install it with: apt-get install -y octave octave-control"
  fi
else
  echo "== Octave: octave-cli not installed; install it with: apt-get install -y octave octave-control"
fi

# ---- 3./4. table ---------------------------------------------------------------------------
method_name() { # workload key -> description
  case "$1 $2" in
    "W1 xcos-kernel") echo "Xcos scicosim kernel (LSodar)" ;;
    "W1 xcos-full") echo "Xcos scicos_simulate (eval+compile+run)" ;;
    "W3 xcos-kernel-s0") echo "Xcos scicosim kernel, LSodar" ;;
    "W3 xcos-kernel-s4") echo "Xcos scicosim kernel, CVODE Adams" ;;
    "W3 xcos-kernel-s1") echo "Xcos scicosim kernel, CVODE BDF" ;;
    "W3 xcos-full-s"*) echo "Xcos scicos_simulate, solver ${2#xcos-full-s}" ;;
    "W1 octave-lsim") echo "Octave lsim (closed loop, c2d ZOH)" ;;
    "W1 octave-filter") echo "Octave filter() (vectorised, no solver)" ;;
    "W3 octave-lsim") echo "Octave lsim (FOH at 1 us)" ;;
    "W3 octave-ode45") echo "Octave ode45 (rtol 1e-6, atol 1e-9)" ;;
    "W2 xcos-context") echo "Xcos scicos_simulate + context" ;;
    "W2 xcos-compiled-once") echo "Xcos compiled once, scicosim" ;;
    "W2 octave-lsim") echo "Octave lsim, loop rebuilt per kp" ;;
    *) echo "$2" ;;
  esac
}
echo
echo "== piezosim against the peers (medians; speed-up = peer time / piezosim time)"
echo "   piezosim: W1 = simulate() of the engine with its HDF5 log, exact discretisation;"
echo "   W3 = ERKStep DP5(4), rtol 1e-6, rows from dense output (exact_linear = false);"
echo "   W3-exact = the scenario's default: the plant advanced exactly with the sine's state;"
echo "   W2 = time per run of the 1000-run sweep on 1 thread (so W2 rows are per copy)."
row() { printf '%-8s %-42s %12s %13s %9s  %s\n' "$@"; }
row workload "peer (method)" "peer ms" "piezosim ms" speed-up "peer accuracy"
row -------- ------------------------------------------ ------------ ------------- --------- -------------
rows=0
for w in W1 W3 W3-exact W2; do
  case "$w" in W1) pz="$PZ_W1" ;; W2) pz="$PZ_W2" ;; W3) pz="$PZ_W3" ;; W3-exact) pz="$PZ_W3X" ;; esac
  while read -r _ rw key sec csv r1 r2; do
    [[ "$rw" == "${w%-exact}" ]] || continue
    ms="$(awk -v s="$sec" 'BEGIN { printf "%.2f", s * 1e3 }')"
    if [[ -n "$pz" ]]; then
      sp="$(awk -v s="$sec" -v p="$pz" 'BEGIN { printf "%.1fx", s * 1e3 / p }')"
    else sp="n/a"; fi
    if [[ "$w" == W2 ]]; then w2_accuracy "${r1:-0}" "${r2:-0}"; label="$(method_name "$w" "$key"), per copy"
    else accuracy "${w%-exact}" "$csv"; label="$(method_name "${w%-exact}" "$key")"; fi
    row "$w" "$label" "$ms" "${pz:--}" "$sp" "$ACC"
    rows=$((rows + 1))
  done <"$RESULTS"
done
((rows)) || echo "(no peer measurements: no peer is installed or every peer run failed)"
[[ -n "$PZ_W1" ]] || echo "note: piezosim-bench printed no W1 line"
[[ -n "$PZ_W3" ]] || echo "note: piezosim-bench printed no W3 line"
[[ -n "$PZ_W2" ]] || echo "note: this piezosim-bench prints no W2 line, so W2 has no speed-up"
[[ -z "$W2_NOTE" ]] || echo "note: $W2_NOTE"
pz_acc="$(sed -n 's/^W1 .*RMS(e) \([^ )]*\).*/W1 RMS(e) = \1 m (golden 5.4342e-06 m)/p; s/^W3 .*max error \([^ ]*\) of the peak.*/W3 max error \1 of the peak/p; s/^W3-exact .*max error \([^ ]*\) of the peak.*/W3-exact max error \1 of the peak/p' "$OUT/piezosim-bench.txt" | paste -sd ';' - | sed 's/;/; /g')"
[[ -z "$pz_acc" ]] || echo "piezosim accuracy (from piezosim-bench): $pz_acc"
[[ -z "$KEEP" ]] || echo "traces and logs kept in $OUT"
((BENCH_RC == 0)) || { echo "run_peers: piezosim-bench failed (exit $BENCH_RC)"; exit 1; }
exit 0
