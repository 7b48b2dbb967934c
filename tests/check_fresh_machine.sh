#!/bin/sh
# check_fresh_machine.sh - make check-fresh-machine: the README's two
# commands on a really fresh Debian 12, as root in a chroot.
#
# A pre-provisioned machine cannot show that `make deps` installs all the
# project needs; a root with nothing but the baseline can.  Stages:
#   base     once, then cached: debootstrap --variant=minbase, plus make,
#            gcc, g++ and git (the baseline a user is told to have), package
#            lists and downloads removed; kept as the tarball
#            $FRESH_ROOT/base-$FRESH_SUITE.tar, which holds none of the
#            project's packages
#   unpack   a new root from that tarball, every run
#   clone    git clone of this repository's committed HEAD (untracked or
#            uncommitted files cannot stand in for a missing one)
#   test     make test  (the README's first command; make deps installs the
#            packages)
#   train    make train (the second)
#   status   git status --porcelain must be empty in the clone
#   retest   make test again: the same count as the first run, so no test
#            depended on what the first run happened to install
#   targets  make check-targets in the chroot: every target of make help
#            from a clean tree, on the fresh machine
# Each stage's output is in $FRESH_ROOT/logs/<stage>.log; a failing stage
# prints its last lines.  The chroot is a mount point and has /proc and /sys
# (with its submounts) bind-mounted and a /dev of its own only while a stage
# runs there, and a trap unmounts them whatever happens; a stage that turns
# the chroot's /dev/null into a file fails.  The unpacked root is removed after a passing run and
# kept after a failing one, to look into.
#
# Settings (the Makefile passes them): FRESH_ROOT (the cache), FRESH_SUITE,
# FRESH_MIRROR, FRESH_SECURITY (mirrors).  The host's apt network settings
# (proxy, Check-Valid-Until, Check-Date) are copied into the chroot.
set -u
FRESH_ROOT=${FRESH_ROOT:-build/fresh-root}
SUITE=${FRESH_SUITE:-bookworm}
MIRROR=${FRESH_MIRROR:-http://deb.debian.org/debian}
SECURITY=${FRESH_SECURITY:-http://deb.debian.org/debian-security}
BASELINE="make gcc g++ git"
REPO=/root/gnp-tsrl

say() { echo "check-fresh-machine: $*"; }
die() { echo "check-fresh-machine: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || die "must run as root (debootstrap, chroot, mount)"
command -v debootstrap >/dev/null || die "debootstrap not found (make check-fresh-machine installs it)"
src=$(git rev-parse --show-toplevel) || die "not in a git repository"
head=$(git -C "$src" rev-parse HEAD) || exit 1
mkdir -p "$FRESH_ROOT/logs" && FRESH_ROOT=$(cd "$FRESH_ROOT" && pwd -P) || exit 1
LOGS=$FRESH_ROOT/logs
base=$FRESH_ROOT/base-$SUITE.tar
root=$FRESH_ROOT/root
t0=$(date +%s)

# ---- mounts ------------------------------------------------------------------
# The root itself is bind-mounted on itself, so that "/" in the chroot is a
# mount point as on a machine (ip netns add makes / a slave mount, which
# needs one), and made private so that nothing mounted in it reaches the
# host.  /sys comes with its submounts (Slurm's slurmd needs
# /sys/fs/cgroup).  Every mount is made a slave, recursively: unmounting it
# can never unmount anything of the host's, whatever the host's propagation.
MOUNTS="proc sys"
mounted() { grep -q " $1 " /proc/mounts; }
unmount_all() { # DIR: unmount whatever this script mounted under DIR, and DIR
    if mounted "$1"; then
        umount -R "$1" 2>/dev/null || umount -R -l "$1"
    fi
    # And what a test left mounted there (ip netns add mounts run/netns),
    # deepest first.
    for m in $(awk -v d="$1/" 'index($2, d) == 1 {print $2}' /proc/mounts | sort -r); do
        umount -l "$m"
    done
}
# /dev of the chroot's own, not the host's bound in: the few nodes a
# machine's programs open, a devpts instance and a /dev/shm (Open MPI's
# shared memory).  What the tests do to /dev (a writer that replaced a
# device, a package's script) stays in the chroot, and chroot_dev_ok says
# whether it did.
make_dev() { # DIR
    mount -t tmpfs -o mode=755,nosuid tmpfs "$1/dev" || return 1
    for n in "null 1 3" "zero 1 5" "full 1 7" "random 1 8" "urandom 1 9" "tty 5 0"; do
        set -- "$1" $n
        mknod -m 666 "$1/dev/$2" c "$3" "$4" || return 1
        set -- "$1"
    done
    mkdir -p "$1/dev/pts" "$1/dev/shm" || return 1
    mount -t devpts -o newinstance,ptmxmode=0666,mode=620 devpts "$1/dev/pts" || return 1
    mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs "$1/dev/shm" || return 1
    ln -s pts/ptmx "$1/dev/ptmx" && ln -s /proc/self/fd "$1/dev/fd" &&
        ln -s /proc/self/fd/0 "$1/dev/stdin" && ln -s /proc/self/fd/1 "$1/dev/stdout" &&
        ln -s /proc/self/fd/2 "$1/dev/stderr"
}
chroot_dev_ok() { # DIR: the chroot's /dev/null and /dev/full are still devices
    [ -c "$1/dev/null" ] && [ -c "$1/dev/full" ]
}
mount_all() { # DIR
    mount --bind "$1" "$1" && mount --make-private "$1" || { echo "cannot bind-mount $1 on itself"; return 1; }
    for m in $MOUNTS; do
        how=--bind
        [ "$m" != sys ] || how=--rbind
        mkdir -p "$1/$m" && mount $how "/$m" "$1/$m" && mount --make-rslave "$1/$m" ||
            { echo "cannot bind-mount /$m on $1/$m"; return 1; }
    done
    mkdir -p "$1/dev" && make_dev "$1" || { echo "cannot make $1/dev"; return 1; }
}
# Remove a root only with nothing mounted in it, and never across a mount.
remove_root() { # DIR
    unmount_all "$1"
    if grep -q " $1/" /proc/mounts; then echo "something is still mounted under $1: not removing it"; return 1; fi
    rm -rf --one-file-system "$1"
}
# On an interrupt, what still runs in the chroot (started by this script,
# found by its root directory) is stopped first, so the mounts come free.
kill_inside() { # DIR
    for p in /proc/[0-9]*; do
        [ "$(readlink "$p/root" 2>/dev/null)" != "$1" ] || kill "${p#/proc/}" 2>/dev/null
    done
}
current=
cleanup() {
    [ -n "$current" ] || return 0
    kill_inside "$current"
    sleep 1
    unmount_all "$current"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# in_root DIR COMMAND: run COMMAND with sh in the chroot DIR, as root, with
# a clean environment (no MAKEFLAGS, PATH or TMPDIR of the host).  In the
# background, waited for: the shell runs a trap only between commands, and
# wait is the one it interrupts.
in_root() {
    current=$1
    mount_all "$1" || { unmount_all "$1"; return 1; }
    env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin TERM=dumb \
        chroot "$1" /bin/sh -c "$2" </dev/null &
    wait $!
    rc=$?
    if ! chroot_dev_ok "$1"; then
        echo "check-fresh-machine: this stage replaced the chroot's /dev/null or /dev/full with a file" \
             "(a writer or a test that renames over a device)" >&2
        rc=1
    fi
    unmount_all "$1"
    current=
    return $rc
}

# stage NAME COMMAND...: run, log, time; on failure show the log's end and stop.
stage() {
    name=$1
    shift
    say "$name: started"
    s=$(date +%s)
    "$@" >"$LOGS/$name.log" 2>&1
    rc=$?
    secs=$(($(date +%s) - s))
    if [ $rc -ne 0 ]; then
        tail -n 40 "$LOGS/$name.log" | sed 's/^/  | /'
        die "$name: FAILED after $secs s (exit $rc; log $LOGS/$name.log; root kept in $root)"
    fi
    say "$name: ok in $secs s"
}

# ---- base: the pristine root, once --------------------------------------------
# The settings the tarball was made with: another suite, mirror or baseline
# makes a new one.
key="suite=$SUITE mirror=$MIRROR security=$SECURITY baseline=$BASELINE"
apt_network() { apt-config dump | grep -E '^Acquire::(https?::Proxy|Check-Valid-Until|Check-Date) '; }
make_base() {
    b=$FRESH_ROOT/base.tmp
    remove_root "$b" || return 1
    debootstrap --variant=minbase "$SUITE" "$b" "$MIRROR" || return 1
    printf 'deb %s %s main\ndeb %s %s-updates main\ndeb %s %s-security main\n' \
        "$MIRROR" "$SUITE" "$MIRROR" "$SUITE" "$SECURITY" "$SUITE" >"$b/etc/apt/sources.list"
    # The host reaches the mirror through these (a proxy, a snapshot's dates).
    apt_network >"$b/etc/apt/apt.conf.d/99host-network" || rm -f "$b/etc/apt/apt.conf.d/99host-network"
    echo "apt settings from the host: $(cat "$b/etc/apt/apt.conf.d/99host-network" 2>/dev/null)"
    cp -L /etc/resolv.conf "$b/etc/resolv.conf" || return 1
    in_root "$b" "export DEBIAN_FRONTEND=noninteractive; apt-get update -q &&
        apt-get install -y -q --no-install-recommends $BASELINE && apt-get clean &&
        rm -rf /var/lib/apt/lists/*" || return 1
    # Fresh means fresh: none of the project's packages may be in the cache.
    for p in libbox2d-dev libcmocka-dev qemu-system-arm gcc-arm-none-eabi python3-matplotlib; do
        if chroot "$b" dpkg-query -W -f='${db:Status-Status}\n' "$p" 2>/dev/null | grep -qx installed; then
            echo "base root has $p installed"
            return 1
        fi
    done
    rm -f "$b/etc/resolv.conf"
    tar -C "$b" -cf "$base.tmp" . && mv "$base.tmp" "$base" && echo "$key" >"$base.key" || return 1
    remove_root "$b"
}
if [ -f "$base" ] && [ "$(cat "$base.key" 2>/dev/null)" = "$key" ]; then
    say "base: cached $base ($(du -m "$base" | cut -f1) MB, made $(date -r "$base" '+%Y-%m-%d %H:%M'))"
else
    stage base make_base
fi

# ---- a fresh root, the repository, the README's commands ------------------------
# The host's name server, as a new machine would get its own.
unpack() {
    remove_root "$root" || return 1
    mkdir -p "$root" && tar -C "$root" -xpf "$base" && cp -L /etc/resolv.conf "$root/etc/resolv.conf"
}
stage unpack unpack
clone() {
    git clone --quiet --no-checkout "$src" "$root$REPO" &&
        git -C "$root$REPO" checkout --quiet --detach "$head" &&
        [ "$(git -C "$root$REPO" rev-parse HEAD)" = "$head" ]
}
stage clone clone
say "clone: HEAD $(git -C "$src" log -1 --format='%h %s' "$head")"
[ -z "$(git -C "$src" status --porcelain --untracked-files=no)" ] ||
    say "clone: note: uncommitted changes in $src are not checked (only HEAD is)"

summary() { sed -n 's/^\([0-9]* passed, [0-9]* failed\)$/\1/p' "$LOGS/$1.log" | tail -n 1; }
stage test in_root "$root" "cd $REPO && make test"
first=$(summary test)
say "test: $first"
stage train in_root "$root" "cd $REPO && make train"
tail -n 2 "$LOGS/train.log" | sed 's/^/check-fresh-machine: train: /'
status() {
    dirty=$(git -C "$root$REPO" status --porcelain)
    [ -z "$dirty" ] || { echo "git status --porcelain in the clone is not empty:"; echo "$dirty"; return 1; }
}
stage status status
stage retest in_root "$root" "cd $REPO && make test"
second=$(summary retest)
say "retest: $second"
[ -n "$first" ] && [ "$first" = "$second" ] ||
    die "the first make test said '$first', the second '$second': the first run left tests out (root kept in $root)"
stage targets in_root "$root" "cd $REPO && make check-targets"
say "targets: $(sed -n 's/^\([0-9]* passed, [0-9]* failed\)$/\1/p' "$LOGS/targets.log")"
stage status-after-targets status

remove_root "$root" || die "cannot remove $root"
total=$(($(date +%s) - t0))
say "passed in $((total / 60)) min $((total % 60)) s (logs in $LOGS)"
