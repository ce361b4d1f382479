#!/usr/bin/env bash
# scripts/fresh_machine.sh: the README's first command (or, with --ci, the second) timed on
# a fresh Debian 12 system, packages and all (docs/first_run.md). It makes ROOT, a new
# Debian 12 root (debootstrap, minbase), gives it what a new machine of this workplace has
# (the compilers and tools below, none of railquake's packages), clones this repository's
# HEAD into it and runs the command there in a chroot under /usr/bin/time, which prints the
# wall and CPU time at the end. Needs root, a Debian host and the network (deb.debian.org).
#   usage: scripts/fresh_machine.sh [--ci] ROOT
# ROOT must not exist yet: a root that has run once holds the packages setup.sh installed,
# so a second run would not measure their installation. Remove it afterwards with
# `rm -rf ROOT` once this script has ended (it unmounts what it mounted, also on failure).
set -euo pipefail
command=scripts/run.sh
if [ "${1:-}" = "--ci" ]; then command=.ci/run; shift; fi
[ $# -eq 1 ] || { echo "usage: scripts/fresh_machine.sh [--ci] ROOT (a folder that does not exist yet)" >&2; exit 2; }
root=$1
repo=$(cd "$(dirname "$0")/.." && pwd)
[ "$(id -u)" -eq 0 ] || { echo "fresh_machine: needs root (debootstrap, chroot, mount)" >&2; exit 2; }
[ ! -e "$root" ] || { echo "fresh_machine: $root exists; give a new folder" >&2; exit 2; }
command -v debootstrap > /dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap

echo "fresh_machine: making a Debian 12 root in $root (not timed)"
debootstrap --variant=minbase bookworm "$root" http://deb.debian.org/debian > "$root.debootstrap.log" 2>&1 ||
  { tail -20 "$root.debootstrap.log"; exit 1; }
cp /etc/resolv.conf "$root/etc/resolv.conf"
mounted=()
cleanup() {
  local m
  for m in "${mounted[@]}"; do umount -R "$m" 2> /dev/null || umount -l "$m" 2> /dev/null || true; done
}
trap cleanup EXIT
for m in proc dev sys; do
  if [ "$m" = proc ]; then mount -t proc proc "$root/proc"; else mount --rbind "/$m" "$root/$m"; fi
  mounted+=("$root/$m")
done
# what a new machine of this workplace has (/work/.library/env: g++, cmake and CTest,
# GoogleTest, GoogleMock, Google Benchmark, clang-format, clang-tidy, clangd, cppcheck, gdb,
# valgrind), with git, python3 and GNU time for this script
base=(build-essential cmake libgtest-dev libgmock-dev libbenchmark-dev clang-format clang-tidy clangd
      cppcheck gdb valgrind git python3 ca-certificates time)
echo "fresh_machine: installing the new machine's own packages (not timed)"
chroot "$root" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
chroot "$root" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${base[@]}" \
  > "$root.base.log" 2>&1 || { tail -20 "$root.base.log"; exit 1; }
chroot "$root" apt-get clean

git clone -q "$repo" "$root/root/railquake"
echo "fresh_machine: $command in a fresh clone of $(git -C "$repo" rev-parse --short HEAD) (timed)"
chroot "$root" env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
  /usr/bin/time -f "fresh_machine: $command: %e s wall, %U s user + %S s system CPU, exit %x" \
  /usr/bin/env --chdir=/root/railquake "$command"
