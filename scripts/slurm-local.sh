#!/usr/bin/env bash
# A single-node Slurm on this machine, for testing sharded runs (scripts/slurm-mc-test.sh,
# docs/cluster.md): munged, slurmctld and slurmd on localhost with a private configuration,
# key, socket, ports and state under one folder, so a system Slurm or munge (/etc/slurm,
# /etc/munge, /run/munge, ports 6817/6818) is neither read nor touched.
#
# Usage: bash scripts/slurm-local.sh start|stop|status|env      (as root)
#   start   installs Debian's slurm-wlm and munge with apt-get when missing, writes the
#           configuration, starts the three daemons and waits until the node is idle.
#           When its daemons are already up and answering it leaves them as they are;
#           anything else of its own (stale pid files, a daemon left by a killed run) is
#           stopped and cleared first.
#   stop    cancels this cluster's jobs, stops the daemons this script started (only
#           those) and removes the state folder.
#   status  prints the daemons and the node state; exit 0 when all three run and the
#           controller answers, 3 otherwise.
#   env     prints `export SLURM_CONF=...`; `eval "$(bash scripts/slurm-local.sh env)"`
#           points sbatch, squeue, sinfo and scontrol at this cluster.
#
# Environment: ROVER_SLURM_DIR (state folder, default /var/tmp/rover-slurm),
# ROVER_SLURM_PORT (the controller's port, default 6917; slurmd uses the next one),
# ROVER_SLURM_TIMEOUT (seconds for each wait, default 60).
#
# Which daemons are ours: each is started with a path inside the state folder on its
# command line (the configuration, the munge socket), and its pid is recorded in
# pids/NAME.pid. A process counts as ours only if its name matches and its command line
# (or, for slurmstepd, its environment) names the state folder, so a recycled pid or a
# system daemon is never signalled.
set -euo pipefail

state=$(realpath -m "${ROVER_SLURM_DIR:-/var/tmp/rover-slurm}")
port=${ROVER_SLURM_PORT:-6917}
wait_s=${ROVER_SLURM_TIMEOUT:-60}
conf=$state/etc/slurm.conf
# The port in the name tells two such clusters apart; jobs carry it in SLURM_CLUSTER_NAME.
cluster=rover-local-$port
sock=$state/munge-socket/munge.socket
marker=$state/.rover-slurm-local
export SLURM_CONF=$conf

say() { echo "slurm-local: $*"; }
die() { echo "slurm-local: error: $*" >&2; exit 1; }

# The state folder is removed by `stop`: refuse a path that could be someone else's.
case $state in
  / | /var | /var/tmp | /tmp | /root | /home | /etc | /usr) die "ROVER_SLURM_DIR=$state is too broad" ;;
esac

# PIDs of live processes named $1 (zombies, which exit has already ended, aside).
named() {
  local d comm st
  for d in /proc/[0-9]*; do
    # read, not $(cat): no process per entry of /proc.
    read -r comm 2>/dev/null <"$d/comm" || continue
    [ "$comm" = "$1" ] || continue
    read -r st 2>/dev/null <"$d/stat" || continue
    st=${st##*) }
    [ "${st%% *}" != Z ] && echo "${d#/proc/}"
  done
  return 0
}

# PIDs of live processes named $1 (munged, slurmctld, slurmd, slurmstepd) that are ours;
# for $1 = jobs, the processes of this cluster's jobs.
ours() {
  local name=$1 pid d
  [ "$name" != jobs ] || { job_processes; return 0; }
  for pid in $(named "$name"); do
    d=/proc/$pid
    if [[ $(tr '\0' ' ' 2>/dev/null <"$d/cmdline") == *"$state/"* ]] ||
       { [ "$name" = slurmstepd ] && tr '\0' '\n' 2>/dev/null <"$d/environ" | grep -qxF "SLURM_CONF=$conf"; }; then
      echo "${d#/proc/}"
    fi
  done
}

# Live processes named $1 that are not ours (a system Slurm's): reported, never touched.
others() {
  local name=$1 pid mine
  mine=" $(ours "$name" | tr '\n' ' ') "
  for pid in $(named "$name"); do
    [[ $mine == *" $pid "* ]] || echo "$pid"
  done
}

# The recorded pid of daemon $1 when that process is alive and ours, else nothing.
recorded() {
  local pid
  pid=$(cat "$state/pids/$1.pid" 2>/dev/null) || return 0
  [[ $pid =~ ^[0-9]+$ ]] || return 0
  [[ " $(ours "$1" | tr '\n' ' ') " == *" $pid "* ]] && echo "$pid"
  return 0
}

node_state() { timeout 10 sinfo -h -N -n localhost -o %T 2>/dev/null | head -n1 || true; }

healthy() {
  local n
  for n in munged slurmctld slurmd; do [ -n "$(recorded "$n")" ] || return 1; done
  timeout 10 scontrol ping 2>/dev/null | grep -q 'is UP' || return 1
  [[ $(node_state) =~ ^(idle|mixed|allocated|completing)$ ]]
}

show_logs() {
  local f
  for f in "$state"/log/* "$state"/munge/munged.log; do
    [ -s "$f" ] || continue
    echo "---- last lines of $f" >&2
    tail -n 25 "$f" >&2
  done
}

# Processes of this cluster's jobs (Slurm sets SLURM_CLUSTER_NAME and SLURMD_NODENAME in
# a job's environment), other than this script and its callers: normally ended by scancel,
# but left behind when a slurmd or slurmstepd was killed under a running job.
job_processes() {
  local d pid env skip=" $$ " p=$$ st
  while [ "$p" -gt 1 ] && read -r st 2>/dev/null <"/proc/$p/stat"; do
    st=${st##*) }; p=$(cut -d' ' -f2 <<<"$st"); skip+="$p "
  done
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    [[ $skip == *" $pid "* ]] && continue
    mapfile -d '' -t env 2>/dev/null <"$d/environ" || continue
    [[ " ${env[*]} " == *" SLURM_CLUSTER_NAME=$cluster "* && " ${env[*]} " == *" SLURMD_NODENAME=localhost "* ]] &&
      echo "$pid"
  done
  return 0
}

# SIGTERM, then SIGKILL after $2 seconds (default 15), to every process of ours named $1
# (or to this cluster's job processes, for $1 = jobs).
kill_ours() {
  local name=$1 grace=${2:-15} pids i
  pids=$(ours "$name" | tr '\n' ' ')
  [ -n "${pids// /}" ] || return 0
  say "stopping $name (pid ${pids% })"
  # shellcheck disable=SC2086 # a list of pids
  kill -TERM $pids 2>/dev/null || true
  for ((i = 0; i < grace * 2; i++)); do
    [ -z "$(ours "$name")" ] && return 0
    sleep 0.5
  done
  pids=$(ours "$name" | tr '\n' ' ')
  say "$name did not stop in $grace s: SIGKILL to ${pids% }"
  # shellcheck disable=SC2086
  kill -KILL $pids 2>/dev/null || true
  for ((i = 0; i < 10; i++)); do
    [ -z "$(ours "$name")" ] && return 0
    sleep 0.5
  done
  die "could not stop $name (pid $(ours "$name" | tr '\n' ' '))"
}

# Stops everything of ours: the cluster's jobs first (while the controller answers), then
# the daemons from the top down, and with them any job step or job process left by a
# killed slurmd.
stop_all() {
  local jobs i
  if [ -n "$(ours slurmctld)" ] && [ -e "$conf" ]; then
    jobs=$(timeout 10 squeue -h -o %A 2>/dev/null | tr '\n' ' ' || true)
    if [ -n "${jobs// /}" ]; then
      say "cancelling jobs ${jobs% }"
      # shellcheck disable=SC2086
      timeout 10 scancel $jobs 2>/dev/null || true
      # Only a live slurmd ends the jobs' processes; without one they are killed below.
      for ((i = 0; i < 20; i++)); do
        [ -n "$(ours slurmd)" ] || break
        [ -z "$(timeout 10 squeue -h -o %A 2>/dev/null || true)" ] && break
        sleep 0.5
      done
    fi
  fi
  kill_ours slurmd
  # Without their slurmd, job steps ignore SIGTERM: a short grace.
  kill_ours slurmstepd 3
  kill_ours jobs 3
  kill_ours slurmctld
  kill_ours munged
  rm -f "$state"/pids/*.pid
}

remove_state() {
  [ -e "$state" ] || return 0
  [ -e "$marker" ] || die "$state exists but was not made by this script; not removing it"
  rm -rf "$state"
}

install_packages() {
  local c missing=() made_policy='' log
  for c in munged mungekey munge unmunge slurmctld slurmd sinfo sbatch squeue scontrol scancel; do
    command -v "$c" >/dev/null || missing+=("$c")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  command -v apt-get >/dev/null || die "missing ${missing[*]} and no apt-get to install slurm-wlm and munge"
  say "installing slurm-wlm and munge with apt-get (missing: ${missing[*]})"
  # Debian's package scripts would start their own munge and slurm services; exit code 101
  # of policy-rc.d tells invoke-rc.d not to (container images often have it already).
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\n# Made by slurm-local.sh for its apt-get install; removed after it.\nexit 101\n' \
      >/usr/sbin/policy-rc.d
    chmod 755 /usr/sbin/policy-rc.d
    made_policy=1
  fi
  log=$(mktemp)
  if ! { apt-get -o DPkg::Lock::Timeout=600 update -qq &&
         DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y -qq \
           --no-install-recommends slurm-wlm munge; } >"$log" 2>&1; then
    [ -z "$made_policy" ] || rm -f /usr/sbin/policy-rc.d
    tail -n 30 "$log" >&2
    rm -f "$log"
    die "apt-get install slurm-wlm munge failed"
  fi
  [ -z "$made_policy" ] || rm -f /usr/sbin/policy-rc.d
  rm -f "$log"
  for c in "${missing[@]}"; do command -v "$c" >/dev/null || die "$c still missing after the install"; done
}

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

write_config() {
  local hw field value node
  # The node's hardware as slurmd sees it: a node declared larger than this is drained.
  hw=$(slurmd -C 2>/dev/null | head -n1) || die "slurmd -C failed"
  node="NodeName=localhost NodeAddr=127.0.0.1"
  for field in CPUs Boards SocketsPerBoard CoresPerSocket ThreadsPerCore RealMemory; do
    value=$(grep -oE "(^| )$field=[0-9]+" <<<"$hw" | cut -d= -f2) || die "no $field in 'slurmd -C': $hw"
    node+=" $field=$value"
  done
  cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: a single-node Slurm for tests; removed by its 'stop'.
ClusterName=$cluster
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# Our own munged, so a system munge (and its key) is left alone.
AuthInfo=socket=$sock
# No cgroups: they need a writable cgroup tree, which containers seldom give.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
# CPUs are the only consumable: with memory consumable too, a job asking for none would
# get the whole node's memory and the array's tasks would run one at a time.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# A node that was down comes back when its slurmd registers with a valid configuration.
ReturnToService=2
# Finished jobs stay visible to scontrol for 10 minutes (there is no accounting database).
MinJobAge=600
MailProg=/bin/true
StateSaveLocation=$state/spool/slurmctld
SlurmdSpoolDir=$state/spool/slurmd
SlurmctldPidFile=$state/run/slurmctld.pid
SlurmdPidFile=$state/run/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
$node State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

# munged runs as the munge user when Debian's package made one; its key must then be
# owned by that user and readable by no one else, and its folder writable by no one else.
munge_user() { if id munge >/dev/null 2>&1; then echo munge; else echo root; fi; }

make_munge_key() {
  local user key=$state/munge/munge.key
  user=$(munge_user)
  install -d -m 0700 -o "$user" -g "$(id -gn "$user")" "$state/munge"
  # The socket's folder must be searchable by all (munged checks), the key's by no one.
  install -d -m 0755 -o "$user" -g "$(id -gn "$user")" "$state/munge-socket"
  if [ ! -s "$key" ]; then
    if command -v mungekey >/dev/null; then
      mungekey --create --keyfile="$key" --force >/dev/null
    else
      dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
    fi
  fi
  chown "$user:$(id -gn "$user")" "$key"
  chmod 0400 "$key"
}

# Starts "$@" as daemon $1's process in a session of its own (so a signal to the caller's
# process group does not reach it), appending its output to log/$1.out; records its pid.
launch() {
  local name=$1 pid
  shift
  setsid "$@" </dev/null >>"$state/log/$name.out" 2>&1 &
  pid=$!
  echo "$pid" >"$state/pids/$name.pid"
  sleep 0.3
  [[ $(cat "/proc/$pid/comm" 2>/dev/null) == "$name" ]] || fail "$name exited at once"
}

# Waits until "$@" succeeds, at most $wait_s seconds; fails with the logs otherwise.
wait_for() {
  local what=$1 i
  shift
  for ((i = 0; i < wait_s * 2; i++)); do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.5
  done
  fail "timed out after $wait_s s waiting for $what"
}

# A failed start: the logs, then the daemons stopped (the state folder, with the logs, is
# kept for a look and cleared by the next start).
fail() {
  echo "slurm-local: error: $*" >&2
  ctld_up 2>/dev/null && timeout 10 sinfo -N -l >&2 2>&1
  show_logs
  trap - INT TERM
  stop_all >&2 || true
  echo "slurm-local: logs kept in $state/log; the next start clears them" >&2
  exit 1
}

munge_works() { munge -S "$sock" -n </dev/null | unmunge -S "$sock" >/dev/null; }
ctld_up() { timeout 10 scontrol ping | grep -q 'is UP'; }

# The node idle; a drained or down node (a left-over state) is resumed once on the way.
node_idle() {
  local s
  s=$(node_state)
  case $s in
    idle) return 0 ;;
    drain* | down* | fail*)
      say "node is $s: resuming it"
      timeout 10 scontrol update nodename=localhost state=resume >/dev/null 2>&1 || true ;;
  esac
  return 1
}

start() {
  local t0 t_install pid n
  t0=$SECONDS
  install_packages
  t_install=$((SECONDS - t0))
  if healthy; then
    say "already running (munged $(recorded munged), slurmctld $(recorded slurmctld), slurmd $(recorded slurmd)); node $(node_state)"
    say "use it with: export SLURM_CONF=$conf"
    return 0
  fi
  # Anything of ours that is there is left over from an earlier run: clear it.
  if [ -n "$(ours munged)$(ours slurmctld)$(ours slurmd)$(ours slurmstepd)$(ours jobs)" ] || [ -e "$state" ]; then
    say "clearing a previous run's daemons and state in $state"
    stop_all
    remove_state
  fi
  for n in "$port" $((port + 1)); do
    port_free "$n" || die "port $n is in use by another program; choose others with ROVER_SLURM_PORT"
  done
  trap 'fail "interrupted"' INT TERM
  mkdir -p "$state"/{etc,log,pids,run,spool/slurmctld,spool/slurmd}
  touch "$marker"
  write_config
  make_munge_key

  local user
  user=$(munge_user)
  local as_user=()
  [ "$user" = root ] || as_user=(setpriv --reuid="$user" --regid="$(id -g "$user")" --init-groups)
  launch munged "${as_user[@]}" munged --foreground --socket="$sock" \
    --key-file="$state/munge/munge.key" --pid-file="$state/munge/munged.pid" \
    --seed-file="$state/munge/munged.seed" --log-file="$state/munge/munged.log"
  wait_for "munged to answer on $sock" munge_works
  launch slurmctld slurmctld -D -c -f "$conf"
  wait_for "slurmctld to answer (scontrol ping)" ctld_up
  launch slurmd slurmd -D -N localhost -f "$conf"
  wait_for "the node to be idle in sinfo" node_idle
  trap - INT TERM
  pid="munged $(recorded munged), slurmctld $(recorded slurmctld), slurmd $(recorded slurmd)"
  say "started ($pid) in $((SECONDS - t0)) s (of which installing: $t_install s); node $(node_state)"
  say "use it with: export SLURM_CONF=$conf"
}

stop() {
  local n p
  if [ -z "$(ours munged)$(ours slurmctld)$(ours slurmd)$(ours slurmstepd)$(ours jobs)" ] && [ ! -e "$state" ]; then
    say "not running"
  else
    stop_all
    remove_state
    say "stopped; removed $state"
  fi
  for n in munged slurmctld slurmd; do
    p=$(others "$n" | tr '\n' ' ')
    [ -z "${p// /}" ] || say "left alone: $n pid ${p% } (not started by this script)"
  done
}

status() {
  local n pid rc=0
  for n in munged slurmctld slurmd; do
    pid=$(recorded "$n")
    if [ -n "$pid" ]; then
      say "$n running, pid $pid"
    else
      say "$n not running"
      rc=3
    fi
  done
  if [ "$rc" = 0 ] && ctld_up 2>/dev/null; then
    say "node localhost: $(node_state); SLURM_CONF=$conf"
  else
    rc=3
  fi
  return "$rc"
}

[ "$(id -u)" = 0 ] || die "run as root (it installs packages and runs slurmctld as SlurmUser=root)"
case ${1:-} in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
