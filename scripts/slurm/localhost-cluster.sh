#!/usr/bin/env bash
# A single-node Slurm cluster on localhost, for trying scripts/slurm/sweep.sbatch and for the
# cluster test (tests/scripts/cluster_sweep_test.sh):
#
#   scripts/slurm/localhost-cluster.sh start  [DIR]   start munged, slurmctld and slurmd; wait
#                                                     until the node is idle; print
#                                                     `export SLURM_CONF=DIR/slurm.conf`
#   scripts/slurm/localhost-cluster.sh status [DIR]   say what runs; exit 0 if the cluster is up
#   scripts/slurm/localhost-cluster.sh stop   [DIR]   cancel its jobs, stop the three daemons
#
# Typical use:  eval "$(sudo scripts/slurm/localhost-cluster.sh start)"; sbatch ...; squeue;
#               sudo scripts/slurm/localhost-cluster.sh stop
#
# DIR (default $FORMSIM_SLURM_DIR, else /tmp/formsim-slurm) holds everything the cluster owns:
# its munge key, socket and seed, slurm.conf, the controller's state, slurmd's spool, the pid
# files and the logs (DIR/log). Nothing outside DIR is written or read, so the cluster lives
# beside a system munge or Slurm without touching them: its own munged on its own socket with
# its own key (a private cluster needs no shared key, so /etc/munge/munge.key is never used),
# its own ports (free ones picked at start), ClusterName=formsim-local. Every address in
# slurm.conf is 127.0.0.1, and both daemons listen on 127.0.0.1 only when the host name
# resolves to a loopback address, as Debian's /etc/hosts has it (see bind_parameters).
# DIR's path must be short (< ~80 characters): it holds Unix sockets.
#
# Needs root (slurmd starts job steps as the submitting user) and Debian's slurm-wlm and munge
# packages (scripts/install-deps.sh). No systemd: the daemons are started directly, so this
# also works in a container. Start and stop are idempotent: start on a running cluster only
# checks it, stop on a stopped one does nothing.
#
# Exit status: 0 done; 1 a daemon failed (its log is printed); 2 usage; 3 this machine cannot
# run the cluster at all (not root, a program missing): the test reports that as a skip.
#
# Environment: FORMSIM_SLURM_DIR (DIR), FORMSIM_SLURM_TIMEOUT_S (30: how long start waits for
# each daemon and for the node to become idle; stop waits as long for jobs and daemons to end).
set -euo pipefail

usage() {
  echo "usage: $0 start|stop|status [DIR]" >&2
  exit 2
}
[ "$#" -ge 1 ] && [ "$#" -le 2 ] || usage
action="$1"
dir="${2:-${FORMSIM_SLURM_DIR:-/tmp/formsim-slurm}}"
timeout_s="${FORMSIM_SLURM_TIMEOUT_S:-30}"

say() { echo "localhost-cluster: $*" >&2; }

case "$dir" in
  /*) ;;
  *) dir="$PWD/$dir" ;;
esac
conf="$dir/slurm.conf"
munge_socket="$dir/munge/munge.socket"
node="$(hostname -s 2>/dev/null || hostname)"

# The pid in FILE if that process is alive and is PROGRAM (a stale pid file whose number was
# reused by another process does not count).
live_pid() {
  local file="$1" program="$2" pid
  [ -s "$file" ] || return 1
  pid="$(tr -dc '0-9' < "$file")"
  [ -n "$pid" ] && [ -r "/proc/$pid/comm" ] || return 1
  # Debian installs the daemons as alternatives (slurmd -> slurmd-wlm), so comm may carry -wlm.
  case "$(cat "/proc/$pid/comm")" in
    "$program" | "$program-wlm") echo "$pid" ;;
    *) return 1 ;;
  esac
}

# Runs a Slurm client command against this cluster, bounded in time.
client() {
  SLURM_CONF="$conf" timeout 15 "$@"
}

munge_ok() {
  munge -n -S "$munge_socket" 2>/dev/null | unmunge -S "$munge_socket" >/dev/null 2>&1
}

node_state() {  # idle, mixed, allocated, down*, drained, ... or empty when the controller is down
  client sinfo -h -N -n "$node" -o '%T' 2>/dev/null | head -n 1
}

print_logs() {
  local f
  for f in "$dir/log"/*.log; do
    [ -f "$f" ] || continue
    echo "----- $f (last 30 lines) -----" >&2
    tail -n 30 "$f" >&2
  done
}

fail() {
  say "error: $*"
  print_logs
  exit 1
}

# wait_for SECONDS COMMAND...: polls COMMAND every 0.2 s until it succeeds; fails on timeout.
wait_for() {
  local limit="$1"
  shift
  local end=$((SECONDS + limit))
  until "$@"; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.2
  done
}

cannot_run() {
  say "cannot run a Slurm cluster here: $*"
  exit 3
}

check_machine() {
  [ "$(id -u)" -eq 0 ] || cannot_run "needs root (slurmd starts job steps as the submitting user); try sudo"
  local p
  for p in munged munge unmunge slurmctld slurmd sinfo squeue scontrol scancel sbatch timeout; do
    command -v "$p" >/dev/null 2>&1 ||
      cannot_run "'$p' not found (install slurm-wlm and munge: scripts/install-deps.sh)"
  done
  [ -x /usr/bin/python3 ] || cannot_run "/usr/bin/python3 not found (it picks the free ports)"
}

# Two free TCP ports on 127.0.0.1, held open together while they are picked so that they differ.
free_ports() {
  /usr/bin/python3 - <<'EOF'
import socket
held = []
for _ in range(2):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    held.append(s)
print(" ".join(str(s.getsockname()[1]) for s in held))
EOF
}

# NoCtldInAddrAny,NoInAddrAny make both daemons listen on the address the host name resolves
# to, whatever the addresses in slurm.conf say: that is 127.0.0.1 only when the name resolves
# to a loopback address (as Debian's /etc/hosts has it). Elsewhere (a name that resolves to the
# machine's network address, or not at all) they listen on all addresses, and only munge's
# private key keeps other machines out.
bind_parameters() {
  local address
  address="$(getent ahostsv4 "$node" 2>/dev/null | awk 'NR == 1 {print $1}')"
  case "$address" in
    127.*) echo "CommunicationParameters=NoCtldInAddrAny,NoInAddrAny" ;;
    *)
      say "note: $node resolves to '${address:-nothing}', not to a loopback address, so the" \
          "daemons listen on all addresses (munge's private key still keeps others out)"
      echo "# $node resolves to '${address:-nothing}': the daemons listen on all addresses"
      ;;
  esac
}

write_conf() {
  local ctld_port="$1" slurmd_port="$2" cpus bind
  cpus="$(nproc)"
  bind="$(bind_parameters)"
  cat > "$conf" <<EOF
# Written by scripts/slurm/localhost-cluster.sh: a single-node cluster on 127.0.0.1.
ClusterName=formsim-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
$bind
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# No cgroups, no accounting: nothing here needs a systemd or a database.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
# One CPU per task by default, so array tasks run side by side, one per CPU.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# Schedule as soon as a job is submitted or ends (the defaults wait up to 3 s).
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0
ReturnToService=2
# The node is what nproc reports; only CPUs are counted (memory is left unconstrained), and
# config_overrides keeps the node up if the hardware's layout differs from this line.
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=256 State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munged() {
  if live_pid "$dir/run/munged.pid" munged >/dev/null && munge_ok; then return 0; fi
  # munged checks these permissions: the key private to root, the socket's folder reachable by
  # all (clients run as any user) and writable by root only.
  install -d -m 700 "$dir/munge-key"
  install -d -m 755 "$dir/munge"
  if [ ! -s "$dir/munge-key/munge.key" ]; then
    if command -v mungekey >/dev/null 2>&1; then
      mungekey --create --keyfile="$dir/munge-key/munge.key"
    else
      dd if=/dev/urandom of="$dir/munge-key/munge.key" bs=1024 count=1 status=none
    fi
    chmod 600 "$dir/munge-key/munge.key"
  fi
  rm -f "$munge_socket" "$munge_socket.lock"
  munged --socket="$munge_socket" --key-file="$dir/munge-key/munge.key" \
    --pid-file="$dir/run/munged.pid" --seed-file="$dir/munge-key/munged.seed" \
    --log-file="$dir/log/munged.log" < /dev/null >> "$dir/log/munged.log" 2>&1 ||
    fail "munged did not start"
  wait_for "$timeout_s" munge_ok || fail "munged does not answer on $munge_socket"
}

start() {
  check_machine
  install -d -m 755 "$dir" "$dir/log" "$dir/run"
  if live_pid "$dir/run/slurmctld.pid" slurmctld >/dev/null &&
     live_pid "$dir/run/slurmd.pid" slurmd >/dev/null && munge_ok; then
    case "$(node_state)" in
      idle | mixed | allocated | completing)
        say "already running in $dir"
        echo "export SLURM_CONF=$conf"
        return 0
        ;;
    esac
  fi
  # Anything half-up from an earlier attempt goes first, so that the ports and state are fresh.
  stop_daemons quiet
  start_munged
  local ports
  ports="$(free_ports)" || fail "could not pick free ports"
  write_conf ${ports}
  rm -rf "$dir/state" "$dir/spool"
  install -d -m 755 "$dir/state" "$dir/spool"

  SLURM_CONF="$conf" slurmctld -f "$conf" < /dev/null >> "$dir/log/slurmctld.log" 2>&1 ||
    fail "slurmctld exited with status $?"
  ctld_up() { client scontrol ping 2>/dev/null | grep -q 'is UP'; }
  wait_for "$timeout_s" ctld_up || fail "slurmctld does not answer within ${timeout_s} s"
  SLURM_CONF="$conf" slurmd -f "$conf" -N "$node" < /dev/null >> "$dir/log/slurmd.log" 2>&1 ||
    fail "slurmd exited with status $?"
  node_is_idle() { [ "$(node_state)" = idle ]; }
  if ! wait_for "$timeout_s" node_is_idle; then
    client sinfo -N -l >&2 || true
    client sinfo -R >&2 || true
    fail "node $node not idle within ${timeout_s} s (state: '$(node_state)')"
  fi
  say "up in $dir: node $node, $(nproc) CPUs, controller on 127.0.0.1:$(echo $ports | cut -d' ' -f1)"
  echo "export SLURM_CONF=$conf"
}

# Sends TERM to the daemon in PIDFILE, then KILL if it is still there after the timeout.
stop_one() {
  local file="$1" program="$2" pid
  pid="$(live_pid "$file" "$program")" || { rm -f "$file"; return 0; }
  kill -TERM "$pid" 2>/dev/null || true
  gone() { [ ! -d "/proc/$pid" ] || [ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" = Z ]; }
  if ! wait_for "$timeout_s" gone; then
    say "$program (pid $pid) ignored TERM for ${timeout_s} s; killing it"
    kill -KILL "$pid" 2>/dev/null || true
    wait_for 5 gone || say "warning: $program (pid $pid) is still there"
  fi
  rm -f "$file"
}

stop_daemons() {
  local quiet="${1:-}"
  if live_pid "$dir/run/slurmctld.pid" slurmctld >/dev/null; then
    # Jobs first, so that no slurmstepd outlives the cluster.
    local jobs
    jobs="$(client squeue -h -o '%A' 2>/dev/null | sort -u | tr '\n' ' ')" || jobs=""
    if [ -n "${jobs// /}" ]; then
      [ -n "$quiet" ] || say "cancelling jobs $jobs"
      # shellcheck disable=SC2086
      client scancel $jobs 2>/dev/null || true
      no_jobs() { [ -z "$(client squeue -h -o '%A' 2>/dev/null)" ]; }
      wait_for "$timeout_s" no_jobs || say "warning: jobs still listed after ${timeout_s} s"
    fi
  fi
  stop_one "$dir/run/slurmd.pid" slurmd
  stop_one "$dir/run/slurmctld.pid" slurmctld
  stop_one "$dir/run/munged.pid" munged
  rm -f "$munge_socket" "$munge_socket.lock"
}

stop() {
  [ -d "$dir" ] || { say "nothing in $dir"; return 0; }
  [ "$(id -u)" -eq 0 ] || cannot_run "needs root to stop root's daemons"
  stop_daemons
  say "stopped (logs kept in $dir/log)"
}

status() {
  local up=0 p
  for p in munged slurmctld slurmd; do
    local pid
    if pid="$(live_pid "$dir/run/$p.pid" "$p")"; then
      say "$p running (pid $pid)"
    else
      say "$p not running"
      up=1
    fi
  done
  if [ "$up" -eq 0 ]; then
    client sinfo -N >&2 || up=1
    echo "export SLURM_CONF=$conf"
  fi
  return "$up"
}

case "$action" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) usage ;;
esac
