#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench/slurm_suite.sh, for real, on a single-node Slurm started on this machine.
#
#   bash tools/slurm-local.sh
#
# Contract:
# 1. Installs what is missing (tools/install-deps.sh --slurm: slurm-wlm, munge). When that
#    fails, prints "slurm-local: SKIPPED: <reason>" and exits 0 if JB_SLURM_OPTIONAL=1 (for a
#    developer's machine without apt), else 1 (CI: .ci/run does not set it, a skip fails).
# 2. Starts munged, slurmctld and slurmd as private daemons of this script, everything (munge
#    key and socket, slurm.conf, state, spool, logs, pids) in one mktemp -d folder; free ports;
#    one node (this host: nproc CPUs, its memory), partition `debug`. The system's Slurm and
#    munge configuration (/etc/slurm, /etc/munge) is neither read nor changed: SLURM_CONF is
#    exported for every Slurm command. Waits (60 s at most) for the node to be idle.
# 3. Submits `bench/slurm_suite.sh --quick 4`: the quick suite (`jointbench run --quick`) as a
#    job array of 4 shards and the merge job; prints squeue lines while they run (15 min at
#    most), then the jobs' final states (accounting is off: sacct has no data; the closest
#    equivalents, `sacct -c` on the jobcomp/filetxt records and `scontrol show job`, are
#    printed, labelled; all 5 jobs must be COMPLETED with exit code 0:0).
# 4. Runs the quick suite unsharded (`jointbench run --quick --jobs 1`, one run at a time like
#    each shard) and requires `jointbench compare UNSHARDED MERGED` to report 0 regressed,
#    0 missing, 0 new, and every column of runs.csv other than the times and `jobs` to be
#    byte-identical per (case, solver, elements, tolerance).
# Exits 0 with "slurm-local: OK (4 shards, N rows identical)" iff all of this holds, 1 otherwise.
# On exit, whatever happens, the jobs are cancelled, the daemons stopped and the folder removed.
#
# Environment: JOINTBENCH (the binary; default build/jointbench of this repository),
# JB_SLURM_OPTIONAL=1 (a failed installation skips with exit 0), JB_SLURM_KEEP=1 (keep the
# temporary folder: conf, logs, results), JB_SLURM_TIMEOUT (seconds to wait for the jobs, 900).
# Run as root (the daemons run as root, SlurmUser=root). Takes about 20 s on 2 cores.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jb=${JOINTBENCH:-$repo/build/jointbench}
shards=4
job_timeout=${JB_SLURM_TIMEOUT:-900}
py=/usr/bin/python3

say() { echo "slurm-local: $*"; }
skip() {
  say "SKIPPED: $*"
  if [[ "${JB_SLURM_OPTIONAL:-0}" == 1 ]]; then exit 0; fi
  say "(set JB_SLURM_OPTIONAL=1 to make a skip exit 0)"
  exit 1
}
tmp="" munged_pid="" ctld_pid="" slurmd_pid="" job_ids=()
print_logs() {
  [[ -n "$tmp" ]] || return 0
  local f
  # A daemon in the foreground copies its log to its .out: print that one.
  for f in "$tmp"/log/*; do
    [[ -s "$f" ]] || continue
    [[ "$f" == *.log && -s "${f%.log}.out" ]] && continue
    echo "----- $f (last 40 lines)"
    tail -n 40 "$f"
  done
}
fail() {
  say "FAILED: $*" >&2
  print_logs >&2
  exit 1
}

# Stops a daemon started by this script: SIGTERM, up to 15 s, then SIGKILL; reaps it.
stop_pid() {
  local pid=$1 name=$2 i
  [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 150; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    say "$name ($pid) did not stop on SIGTERM: SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}

# Processes started under this Slurm (slurmstepd, job scripts, jointbench) carry our SLURM_CONF
# in their environment: those, and only those, are left over when a job outlived its daemons
# (munged has it too and is stopped last; this script's own commands have ended by then).
stray_pids() {
  local d pid
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    [[ "$pid" != "$$" && "$pid" != "$BASHPID" && "$pid" != "$munged_pid" ]] || continue
    if tr '\0' '\n' 2>/dev/null <"$d/environ" | grep -qxF "SLURM_CONF=$tmp/slurm.conf"; then
      echo "$pid"
    fi
  done
}

cleanup() {
  local rc=$?
  set +e
  trap - INT TERM
  if [[ -n "$ctld_pid" ]] && ((${#job_ids[@]} > 0)); then
    scancel "${job_ids[@]}" 2>/dev/null
    local i
    for ((i = 0; i < 30; i++)); do
      [[ -z "$(squeue -h -j "$(IFS=,; echo "${job_ids[*]}")" 2>/dev/null)" ]] && break
      sleep 0.5
    done
  fi
  stop_pid "$slurmd_pid" slurmd
  stop_pid "$ctld_pid" slurmctld
  if [[ -n "$tmp" ]]; then
    local strays=()
    mapfile -t strays < <(stray_pids)
    if ((${#strays[@]} > 0)); then
      say "stopping processes left by the jobs: ${strays[*]}"
      kill -KILL "${strays[@]}" 2>/dev/null
    fi
  fi
  stop_pid "$munged_pid" munged
  if [[ -n "$tmp" && -d "$tmp" ]]; then
    if [[ "${JB_SLURM_KEEP:-0}" == 1 ]]; then
      say "kept $tmp (JB_SLURM_KEEP=1)"
    else
      rm -rf "$tmp"
    fi
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

[[ "$(id -u)" -eq 0 ]] || skip "needs root (the daemons run as root)"
[[ -x "$jb" ]] || fail "jointbench binary '$jb' not found (build it, or set JOINTBENCH)"
[[ -x "$py" ]] || fail "$py not found"

# ---- 1. packages
if ! timeout 900 bash "$repo/tools/install-deps.sh" --slurm; then  # bounded: a stalled apt skips
  skip "tools/install-deps.sh --slurm failed (apt-get could not install slurm-wlm, munge)"
fi
for c in munged mungekey munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel \
  sacct; do
  command -v "$c" >/dev/null || skip "'$c' not found after tools/install-deps.sh --slurm"
done

# ---- 2. a private single-node Slurm
tmp=$(mktemp -d /tmp/slurm-local.XXXXXX)
mkdir -p "$tmp"/{munge,state,spool,run,log,results}
chmod 711 "$tmp" "$tmp/munge"  # munged wants its socket's folders searchable by all, not writable
export SLURM_CONF="$tmp/slurm.conf"  # before any Slurm command: no DNS lookup of a config server
say "folder $tmp"

sock="$tmp/munge/munge.socket"
if ! mungekey --create --keyfile="$tmp/munge/munge.key" 2>"$tmp/log/mungekey.log"; then
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
fi
chmod 400 "$tmp/munge/munge.key"
# -F: in the foreground, so that $! is munged itself; -f: root owns the key and runs it.
munged -F -f --socket="$sock" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/run/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" \
  >>"$tmp/log/munged.out" 2>&1 &
munged_pid=$!
for ((i = 0; ; i++)); do
  if munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1; then break; fi
  kill -0 "$munged_pid" 2>/dev/null || fail "munged exited"
  ((i < 100)) || fail "munged did not answer on $sock within 10 s"
  sleep 0.1
done
say "munged ($munged_pid) on $sock"

# Two free TCP ports below the ephemeral range (a bind test on every address).
ctld_port="" slurmd_port=""
read -r ctld_port slurmd_port < <("$py" - <<'EOF'
import random, socket
ports = []
for p in random.sample(range(20000, 32000), 400):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        s.bind(("0.0.0.0", p))
        ports.append(p)
    except OSError:
        pass
    finally:
        s.close()
    if len(ports) == 2:
        break
print(*ports)
EOF
) || true
[[ -n "${slurmd_port:-}" ]] || fail "no two free TCP ports found in 20000-31999"

host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)
cat >"$SLURM_CONF" <<EOF
# Written by tools/slurm-local.sh: a single-node Slurm living in $tmp.
ClusterName=jblocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
# CPUs only: memory is not a consumable, so that shards run side by side, one per CPU.
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# No accounting storage, so sacct has nothing; a completion record per job instead.
JobCompType=jobcomp/filetxt
JobCompLoc=$tmp/log/jobcomp.txt
# Keep finished jobs in slurmctld for an hour (scontrol show job then reports their exit codes).
MinJobAge=3600
InactiveLimit=0
KillWait=10
SlurmdTimeout=300
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
say "slurm.conf: SlurmctldHost=$host(127.0.0.1) ports $ctld_port/$slurmd_port," \
  "node $host CPUs=$cpus RealMemory=$mem_mb"

# -D: in the foreground (so $! is the daemon), logging to the files of slurm.conf as well.
slurmctld -D -f "$SLURM_CONF" >>"$tmp/log/slurmctld.out" 2>&1 &
ctld_pid=$!
for ((i = 0; ; i++)); do
  scontrol ping 2>/dev/null | grep -q UP && break
  kill -0 "$ctld_pid" 2>/dev/null || fail "slurmctld exited"
  ((i < 300)) || fail "slurmctld did not answer within 30 s"
  sleep 0.1
done
slurmd -D -f "$SLURM_CONF" -N "$host" >>"$tmp/log/slurmd.out" 2>&1 &
slurmd_pid=$!
state=""
for ((i = 0; ; i++)); do
  state=$(sinfo -h -n "$host" -o '%t' 2>/dev/null | head -n 1)
  [[ "$state" == idle ]] && break
  kill -0 "$slurmd_pid" 2>/dev/null || fail "slurmd exited"
  ((i < 120)) || fail "node $host not idle within 60 s (state '$state')"
  sleep 0.5
done
say "slurmctld ($ctld_pid) and slurmd ($slurmd_pid) up; sinfo:"
sinfo

# ---- 3. the quick suite as a job array of 4 shards
results="$tmp/results"
submit_out=$(cd "$tmp/results" && JOINTBENCH="$jb" RESULTS="$results" \
  bash "$repo/bench/slurm_suite.sh" --quick "$shards" --partition=debug --time=00:30:00) ||
  fail "bench/slurm_suite.sh --quick $shards failed: $submit_out"
echo "$submit_out"
if [[ "$submit_out" =~ submitted\ array\ job\ ([0-9]+)\ .*merge\ job\ ([0-9]+) ]]; then
  array_id=${BASH_REMATCH[1]} merge_id=${BASH_REMATCH[2]}
else
  fail "could not read the job ids from bench/slurm_suite.sh's output"
fi
job_ids=("$array_id" "$merge_id")

squeue_format='%.14i %.9P %.18j %.8u %.10T %.9M %.6D %R'
t0=$SECONDS
squeue_failures=0 shown="" shown_at=-100
# Polled every second; printed when the job states change, and every 10 s.
while :; do
  if lines=$(squeue -h -j "$array_id,$merge_id" \
    -t PENDING,RUNNING,CONFIGURING,COMPLETING,SUSPENDED -o "$squeue_format" 2>&1); then
    squeue_failures=0
    [[ -z "$lines" ]] && break
  else
    ((++squeue_failures < 3)) || fail "squeue failed 3 times: $lines"
  fi
  now=$((SECONDS - t0))
  states=$(squeue -h -j "$array_id,$merge_id" -o '%i %T' 2>/dev/null || true)
  if [[ "$states" != "$shown" ]] || ((now - shown_at >= 10)); then
    echo "--- squeue at +$now s"
    squeue -j "$array_id,$merge_id" -o "$squeue_format" | head -n 1
    echo "$lines"
    shown=$states shown_at=$now
  fi
  ((now < job_timeout)) || fail "jobs not finished within $job_timeout s"
  sleep 1
done
say "jobs finished after $((SECONDS - t0)) s"

# Final states. With AccountingStorageType=accounting_storage/none plain sacct has no job data
# (it says "Slurm accounting storage is disabled"). The closest equivalents: `sacct -c`, which
# reads the jobcomp/filetxt records (one per job; JobID there is the raw job id, each array task
# has its own), and what slurmctld still holds (MinJobAge), which is what is checked.
echo "--- sacct -j $array_id,$merge_id (accounting storage is off: expect no data)"
sacct -j "$array_id,$merge_id" -o JobID,JobName,State,ExitCode,Elapsed 2>&1 || true
echo "--- sacct equivalent: sacct -c (job completion records of $tmp/log/jobcomp.txt, raw job ids)"
# Slurm 22.05's filetxt reader warns about fields its writer adds (ArrayJobId, ArrayTaskId).
{ sacct -c -o JobID,JobName%18,Partition,State,ExitCode,Start,End,Elapsed,NodeList 2>&1 || true; } |
  grep -v 'error: Unknown type Array' || true
echo "--- sacct equivalent: scontrol show job (JobId ArrayTaskId JobName JobState ExitCode RunTime)"
ok=1
# One line per array task (in task order), then the merge job.
states=$(scontrol -o show job "$array_id" 2>&1 | sed -E 's/^(.* ArrayTaskId=([0-9]+) .*)$/\2\t\1/' |
  sort -n | cut -f2-; scontrol -o show job "$merge_id" 2>&1)
completed=0
field() { local v; v=$(grep -o " $1=[^ ]*" <<<" $line" | head -n 1) || true; echo "${v#* "$1"=}"; }
while read -r line; do
  [[ -n "$line" ]] || continue
  jid=$(field JobId) task=$(field ArrayTaskId) name=$(field JobName) st=$(field JobState)
  ec=$(field ExitCode) rt=$(field RunTime)
  printf '%-8s %-6s %-18s %-10s %-6s %s\n' "$jid" "${task:--}" "$name" "$st" "$ec" "$rt"
  if [[ "$st" == COMPLETED && "$ec" == 0:0 ]]; then ((++completed)); else ok=0; fi
done <<<"$states"
((completed == shards + 1)) || ok=0
if ((ok == 0)); then
  for f in "$results"/slurm-*.out; do echo "----- $f"; tail -n 20 "$f"; done
  fail "not all of the $shards array tasks and the merge job COMPLETED with exit code 0:0"
fi
[[ -s "$results/merged/runs.csv" ]] || fail "the merge job left no $results/merged/runs.csv"

# ---- 4. the same suite unsharded, compared with the merged shards
say "unsharded: $jb run --quick --out $results/unsharded --jobs 1"
timeout 600 "$jb" run --quick --out "$results/unsharded" --jobs 1 >"$results/unsharded.out" 2>&1 ||
  { tail -n 20 "$results/unsharded.out"; fail "the unsharded run failed"; }
echo "--- jointbench compare --brief UNSHARDED MERGED"
rc=0
cmp_out=$("$jb" compare --brief "$results/unsharded" "$results/merged" 2>&1) || rc=$?
echo "$cmp_out"
((rc == 0)) || fail "jointbench compare exited $rc"
summary_re='^summary: [0-9]+ matched, 0 regressed .*, 0 missing in NEW, 0 new in NEW$'
grep -Eq "$summary_re" <<<"$cmp_out" ||
  fail "jointbench compare does not report 0 regressed, 0 missing, 0 new"

# Every column but the times and `jobs` (bench/harness/run_row.h), as written, per run key.
rows=$("$py" - "$results/unsharded/runs.csv" "$results/merged/runs.csv" <<'EOF'
import csv, sys
skip = {"wall_seconds", "cpu_seconds", "wall_seconds_min", "wall_seconds_max", "jobs"}
key = ("case", "solver", "elements", "tolerance")
def load(path):
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        rows = {}
        for row in r:
            k = tuple(row[c] for c in key)
            if k in rows:
                sys.exit(f"{path}: run {k} twice")
            rows[k] = row
        return r.fieldnames, rows
(ha, a), (hb, b) = load(sys.argv[1]), load(sys.argv[2])
if ha != hb:
    sys.exit(f"headers differ: {ha} vs {hb}")
cols = [c for c in ha if c not in skip and c not in key]
for c in ("status", "iterations", "error", "residual", "energy", "energy_evaluations",
          "gradient_evaluations", "jacobian_evaluations"):
    if c not in cols:
        sys.exit(f"column {c} missing")
bad = [k for k in a.keys() ^ b.keys()]
for k in sorted(a.keys() & b.keys()):
    diff = [c for c in cols if a[k][c] != b[k][c]]
    if diff:
        bad.append((k, {c: (a[k][c], b[k][c]) for c in diff}))
if bad or not a:
    print("\n".join(map(str, bad[:20])) or "no rows", file=sys.stderr)
    sys.exit(f"{len(bad)} runs differ")
print(f"{len(a)} rows, columns compared:", " ".join(cols), file=sys.stderr)
print(len(a))
EOF
) || fail "merged and unsharded runs.csv differ in an accuracy column"
say "OK ($shards shards, $rows rows identical)"
