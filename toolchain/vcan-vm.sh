#!/usr/bin/env bash
# Runs a test script against real SocketCAN (vcan0) inside a throwaway QEMU VM, for machines
# whose kernel lacks AF_CAN (the development and CI machines).
#
#   toolchain/vcan-vm.sh [--cache DIR] [--timeout S] [--] SCRIPT [FILES...]
#
#   SCRIPT      a /bin/sh (busybox ash) script, run inside the VM as `cd /hil && sh SCRIPT`
#               once vcan0 exists and is up. Its exit code is the verdict.
#   FILES       host files or directories copied into the VM at /hil/ (by basename; symlinks
#               followed). Every dynamically linked ELF among them gets the shared libraries
#               `ldd` lists (and the dynamic loader) copied in at the same absolute paths.
#   --cache DIR where the kernel package, the extracted kernel and CAN modules and the base
#               initramfs are kept; default ${XDG_CACHE_HOME:-$HOME/.cache}/explorb-vcan-vm.
#               Built once (in a temporary directory, renamed into place under a lock, so
#               concurrent or interrupted runs never leave a broken cache); `rm -rf` it any time.
#   --timeout S wall-clock limit for the VM in seconds (default 120).
#
# Environment: VCAN_VM_KERNEL_ARGS is appended to the kernel command line (e.g. "printk.time=1"
# with `dmesg` in SCRIPT to see where boot time goes); LD_LIBRARY_PATH, if set, is passed on so
# that the loader resolves the copied libraries as ldd did on the host.
#
# Cache layout: debs/<kernel>.deb (downloaded; safe to delete), kernel-<pkg>/ (uncompressed
# vmlinux, modules/*.ko), base-<pkg>-<hash>/base.cpio.gz (busybox, can-utils and their
# libraries, modules, /init from toolchain/vcan-vm/init; the hash covers the init, busybox and
# can-utils, so editing the init rebuilds only the base), kernel-package (the answer of
# apt-cache, remembered until the package lists change). Each run packs its own tests.cpio.gz
# (/hil/, libraries, /etc/vcan-vm/) and boots `cat base.cpio.gz tests.cpio.gz`.
#
# Inside the VM: a Debian kernel (the package `apt-cache depends linux-image-amd64` names) with
# can, can-raw, can-dev, vcan loaded; busybox at /bin; can-utils (candump, cansend, cangen,
# canbusload) at /usr/bin; PATH=/hil:/usr/bin:/bin:/usr/sbin:/sbin; writable /tmp; no network.
# The script's stdin is /dev/null; its stdout and stderr are the serial console, which is this
# runner's stdout (runner diagnostics, prefixed "vcan-vm:", go to stderr).
#
# Exit code:
#   0  the script exited 0 (both the marker line and QEMU's isa-debug-exit code say so)
#   1  the script exited non-zero (both say so)
#   2  usage error (bad option, missing SCRIPT or FILE, FILE needing a library ldd cannot find)
#   3  the VM could not run or gave no trustworthy verdict; the message says why: a missing
#      host tool (qemu-system-x86_64, busybox-static, cpio, xz, can-utils; toolchain/install-deps.sh
#      installs them), kernel package not resolvable or not downloadable, setup inside the VM
#      failed (insmod, vcan0), timeout, no marker line, or marker and exit code disagree.
#
# Speed (tests/hil smoke test, measured on the 2-core development machine): cold about 9 s
# (download 1 s, extract 3-4 s, base 0.6 s, boot and test 3 s), warm about 3 s. The VM uses TCG,
# not KVM: the /dev/kvm there is a nested shim that stock kernels die in. Facts behind this
# design: /work/shared/docs/VCAN_VM.md.
set -euo pipefail

prog=vcan-vm
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
init_template="$here/vcan-vm/init"
# Bump when the base layout changes, so existing caches are rebuilt rather than misused.
base_format=1
can_utils=(candump cansend cangen canbusload)
modules=(can can-raw can-dev vcan)

usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"; }
usage_error() { echo "$prog: $*" >&2; echo "usage: toolchain/vcan-vm.sh [--cache DIR] [--timeout S] [--] SCRIPT [FILES...] (--help)" >&2; exit 2; }
cannot_run() { echo "$prog: cannot run the VM: $*" >&2; exit 3; }
note() { echo "$prog: $*" >&2; }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

cache="${XDG_CACHE_HOME:-$HOME/.cache}/explorb-vcan-vm"
timeout_s=120
while [ $# -gt 0 ]; do
  case "$1" in
    --cache) [ $# -ge 2 ] || usage_error "--cache needs a directory"; cache="$2"; shift 2 ;;
    --cache=*) cache="${1#--cache=}"; shift ;;
    --timeout) [ $# -ge 2 ] || usage_error "--timeout needs seconds"; timeout_s="$2"; shift 2 ;;
    --timeout=*) timeout_s="${1#--timeout=}"; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    -*) usage_error "unknown option '$1'" ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || usage_error "missing SCRIPT"
[[ "$timeout_s" =~ ^[1-9][0-9]*$ ]] || usage_error "--timeout must be a positive whole number of seconds, got '$timeout_s'"
[ -n "$cache" ] || usage_error "--cache must not be empty"
script="$1"; shift
[ -f "$script" ] || usage_error "SCRIPT '$script' is not a file"
for f in "$@"; do [ -e "$f" ] || usage_error "FILE '$f' does not exist"; done
declare -A seen=()
for f in "$script" "$@"; do
  b=$(basename -- "$f")
  [ -z "${seen[$b]:-}" ] || usage_error "two inputs are both named '$b' in /hil/"
  seen[$b]=1
done

# ---- host tools
qemu=$(command -v qemu-system-x86_64 || true)
[ -n "$qemu" ] || cannot_run "qemu-system-x86_64 is not installed (Debian package qemu-system-x86; toolchain/install-deps.sh installs it)"
for t in cpio gzip xz dpkg-deb apt-get apt-cache timeout flock ldd; do
  command -v "$t" >/dev/null || cannot_run "'$t' is not installed (toolchain/install-deps.sh installs what the VM needs)"
done
busybox=/bin/busybox
if [ ! -x "$busybox" ] || ldd "$busybox" >/dev/null 2>&1; then
  cannot_run "$busybox is missing or not static (Debian package busybox-static)"
fi
can_util_paths=()
for u in "${can_utils[@]}"; do
  p=$(command -v "$u" || true)
  [ -n "$p" ] || cannot_run "'$u' is not installed (Debian package can-utils)"
  can_util_paths+=("$p")
done
[ -f "$init_template" ] || cannot_run "the init template $init_template is missing"

t_start=$(now)
work=$(mktemp -d "${TMPDIR:-/tmp}/vcan-vm.XXXXXX")
cache_tmp=""
cleanup() { rm -rf "$work"; [ -z "$cache_tmp" ] || rm -rf "$cache_tmp"; }
# On a signal stop the VM too (timeout passes the signal on to QEMU), then clean up.
on_signal() {
  [ ! -s "$work/vm.pid" ] || kill -TERM "$(cat "$work/vm.pid")" 2>/dev/null || true
  exit "$1"
}
trap cleanup EXIT
trap 'on_signal 130' INT
trap 'on_signal 143' TERM

# copy_with_libs ROOT ELF: the shared libraries ELF needs (and the loader) into ROOT at their
# host paths. Scripts, data and static ELFs need nothing.
copy_with_libs() {
  local root="$1" elf="$2" out lib
  [ "$(head -c 4 "$elf" | od -An -c | tr -d ' ')" = '177ELF' ] || return 0
  if ! out=$(LC_ALL=C ldd "$elf" 2>&1); then return 0; fi # static
  if grep -q 'not found' <<<"$out"; then
    usage_error "FILE '${elf##*/}' needs libraries ldd cannot find: $(grep 'not found' <<<"$out" | tr -s ' \t' ' ' | tr '\n' ';')"
  fi
  while read -r lib; do
    [ -e "$root$lib" ] && continue
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done < <(awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }' <<<"$out")
}

# pack DIR OUT: a newc cpio of DIR's contents, owned by root, gzip'd.
pack() { (cd "$1" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc -R 0:0 --quiet) | gzip -1 >"$2"; }

# ---- cache: kernel package -> kernel dir (vmlinux, modules) -> base dir (base.cpio.gz)
mkdir -p "$cache" || cannot_run "cannot create the cache directory $cache"
# `apt-cache depends` takes ~0.8 s here (no pkgcache.bin), so its answer is remembered until the
# package lists change.
apt_stamp=$(stat -L -c '%n %Y %s' /var/lib/apt/lists/*_Packages* /etc/apt/sources.list* 2>/dev/null | sha256sum | cut -c1-16 || true)
kpkg=$(awk -v s="$apt_stamp" '$1 == s { print $2 }' "$cache/kernel-package" 2>/dev/null || true)
if [ -z "$kpkg" ]; then
  kpkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '$1 == "Depends:" && $2 ~ /^linux-image-/ { print $2; exit }' || true)
  if [ -n "$kpkg" ]; then
    echo "$apt_stamp $kpkg" >"$cache/kernel-package.$$" && mv -f "$cache/kernel-package.$$" "$cache/kernel-package"
  fi
fi
if [ -z "$kpkg" ]; then
  # Offline or no package lists: fall back to the newest kernel already in the cache.
  kpkg=$(ls -1t "$cache" 2>/dev/null | sed -n 's/^kernel-\(linux-image-.*\)$/\1/p' | head -n 1)
  [ -n "$kpkg" ] || cannot_run "apt-cache cannot resolve linux-image-amd64 to a kernel package (no package lists? run apt-get update) and the cache $cache holds no kernel"
  note "apt-cache cannot resolve linux-image-amd64; using the cached $kpkg"
fi
kdir="$cache/kernel-$kpkg"
base_key=$( { echo "$base_format"; cat "$init_template"; stat -L -c '%n %s %Y' "$busybox" "${can_util_paths[@]}"; } | sha256sum | cut -c1-12)
bdir="$cache/base-$kpkg-$base_key"

build_kernel_dir() {
  local deb_dir="$cache/debs" deb t vmlinuz off m f
  mkdir -p "$deb_dir"
  deb=$(ls -1 "$deb_dir/${kpkg}_"*.deb 2>/dev/null | head -n 1 || true)
  if [ -z "$deb" ]; then
    t=$(now)
    note "cold cache: downloading $kpkg with apt-get download"
    mkdir "$cache_tmp/dl"
    if ! (cd "$cache_tmp/dl" && apt-get download -q -o APT::Sandbox::User=root "$kpkg" >"$cache_tmp/dl.log" 2>&1); then
      cannot_run "the kernel package $kpkg is not downloadable (apt-get download $kpkg): $(tail -n 3 "$cache_tmp/dl.log" | tr '\n' ' ')"
    fi
    deb=$(ls -1 "$cache_tmp/dl/"*.deb 2>/dev/null | head -n 1 || true)
    [ -n "$deb" ] || cannot_run "apt-get download $kpkg produced no .deb"
    mv "$deb" "$deb_dir/"
    deb="$deb_dir/$(basename "$deb")"
    note "downloaded $(basename "$deb") in $(elapsed "$t") s"
  fi
  t=$(now)
  mkdir "$cache_tmp/x" "$cache_tmp/k" "$cache_tmp/k/modules"
  # Only the kernel and the four modules (NAME.ko, or compressed NAME.ko.xz/.zst/.gz).
  local pats=('./boot/vmlinuz-*')
  for m in "${modules[@]}"; do pats+=("*/$m.ko" "*/$m.ko.*"); done
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$cache_tmp/x" --wildcards "${pats[@]}" 2>/dev/null || true
  vmlinuz=$(ls -1 "$cache_tmp/x/boot/"vmlinuz-* 2>/dev/null | head -n 1 || true)
  [ -n "$vmlinuz" ] || cannot_run "no boot/vmlinuz-* in $deb"
  for m in "${modules[@]}"; do
    f=$(find "$cache_tmp/x" -name "$m.ko*" | head -n 1)
    [ -n "$f" ] || cannot_run "no $m.ko in $deb"
    case "$f" in
      *.ko) cp "$f" "$cache_tmp/k/modules/$m.ko" ;;
      *.ko.xz) xz -dc "$f" >"$cache_tmp/k/modules/$m.ko" ;;
      *.ko.zst) command -v zstd >/dev/null || cannot_run "$m.ko is zstd-compressed and zstd is not installed"
                zstd -qdc "$f" >"$cache_tmp/k/modules/$m.ko" ;;
      *.ko.gz) gzip -dc "$f" >"$cache_tmp/k/modules/$m.ko" ;;
      *) cannot_run "unknown module compression: $f" ;;
    esac
  done
  # The bzImage holds an xz-compressed ELF vmlinux with a PVH entry: booting that directly skips
  # the in-guest decompression (about half the boot time under TCG). tail dies of SIGPIPE when
  # xz stops after the first stream; only xz's status counts.
  off=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$vmlinuz" | head -n 1 | cut -d: -f1 || true)
  if [ -n "$off" ] && { tail -c +$((off + 1)) "$vmlinuz" 2>/dev/null || true; } | xz -dc --single-stream >"$cache_tmp/k/vmlinux" 2>/dev/null \
      && [ "$(head -c 4 "$cache_tmp/k/vmlinux" | od -An -c | tr -d ' ')" = '177ELF' ]; then
    :
  else
    note "cannot uncompress $(basename "$vmlinuz"); booting the compressed kernel (slower)"
    cp "$vmlinuz" "$cache_tmp/k/vmlinux"
  fi
  basename "$vmlinuz" >"$cache_tmp/k/kernel-name"
  rm -rf "$cache_tmp/x"
  mv -T "$cache_tmp/k" "$kdir"
  note "extracted the kernel and CAN modules in $(elapsed "$t") s"
}

build_base_dir() {
  local r="$cache_tmp/root" a p
  mkdir -p "$r"/{bin,sbin,usr/bin,usr/sbin,etc/vcan-vm,proc,sys,dev,tmp,run,hil,lib/modules/vcan-vm}
  cp "$busybox" "$r/bin/busybox"
  for a in $("$busybox" --list); do
    [ "$a" = busybox ] || [ -e "$r/bin/$a" ] || ln -s busybox "$r/bin/$a"
  done
  cp "$kdir/modules/"*.ko "$r/lib/modules/vcan-vm/"
  for p in "${can_util_paths[@]}"; do
    cp -L "$p" "$r/usr/bin/"
    copy_with_libs "$r" "$p"
  done
  install -m 0755 "$init_template" "$r/init"
  mkdir "$cache_tmp/b"
  pack "$r" "$cache_tmp/b/base.cpio.gz"
  mv -T "$cache_tmp/b" "$bdir"
}

if [ ! -f "$kdir/vmlinux" ] || [ ! -f "$bdir/base.cpio.gz" ]; then
  exec 9>"$cache/.lock"
  flock 9
  # Under the lock any leftover temporary directory is from an interrupted run.
  rm -rf "$cache"/.tmp.*
  cache_tmp=$(mktemp -d "$cache/.tmp.XXXXXX")
  [ -f "$kdir/vmlinux" ] || build_kernel_dir
  [ -f "$bdir/base.cpio.gz" ] || { t=$(now); build_base_dir; note "built the base initramfs in $(elapsed "$t") s"; }
  rm -rf "$cache_tmp"; cache_tmp=""
  flock -u 9; exec 9>&-
fi

# ---- per-run tests initramfs: /hil/ and /etc/vcan-vm/
r="$work/root"
mkdir -p "$r/hil" "$r/etc/vcan-vm"
cp -L -- "$script" "$r/hil/"
for f in "$@"; do cp -rL -- "$f" "$r/hil/"; done
while IFS= read -r -d '' f; do copy_with_libs "$r" "$f"; done < <(find "$r/hil" -type f -print0)
nonce=$(od -An -tx8 -N8 /dev/urandom | tr -d ' \n')
echo "$nonce" >"$r/etc/vcan-vm/nonce"
basename -- "$script" >"$r/etc/vcan-vm/script"
# Libraries sit at their host paths, so the loader resolves them as on the host; an
# LD_LIBRARY_PATH that ldd saw is passed on so that it does the same inside.
if [ -n "${LD_LIBRARY_PATH:-}" ]; then
  printf 'export LD_LIBRARY_PATH=%q\n' "$LD_LIBRARY_PATH" >"$r/etc/vcan-vm/env"
fi
pack "$r" "$work/tests.cpio.gz"
cat "$bdir/base.cpio.gz" "$work/tests.cpio.gz" >"$work/initrd.gz"

# ---- boot
log="$work/console.log"
t_boot=$(now)
# The VM runs in the background so that a signal reaches on_signal at once.
run_vm() {
  timeout -k 5 "$timeout_s" "$qemu" -nodefaults -no-user-config -accel tcg -m 256 -smp 1 \
    -display none -serial stdio -no-reboot -nic none \
    -device isa-debug-exit,iobase=0xf4,iosize=0x04 \
    -kernel "$kdir/vmlinux" -initrd "$work/initrd.gz" \
    -append "console=ttyS0 quiet panic=-1 mitigations=off i8042.noaux i8042.nokbd ${VCAN_VM_KERNEL_ARGS:-}" \
    </dev/null 2>"$work/qemu.err" &
  echo $! >"$work/vm.pid"
  local rc=0
  wait $! || rc=$?
  echo "$rc" 2>/dev/null >"$work/vm.rc" || true # (gone if the runner was stopped)
}
run_vm | sed -u 's/\r$//' | tee "$log" &
wait $! || true
qrc=$(cat "$work/vm.rc" 2>/dev/null || echo 255)
t_vm=$(elapsed "$t_boot")
t_all=$(elapsed "$t_start")

result=$(grep -ao "VCAN-VM-RESULT $nonce \(PASS\|FAIL\) rc=[0-9]*" "$log" | tail -n 1 || true)
setup=$(grep -a "VCAN-VM-SETUP-FAILED $nonce: " "$log" | tail -n 1 | sed "s/.*VCAN-VM-SETUP-FAILED $nonce: //" || true)
qerr=$(grep -v '^$' "$work/qemu.err" | tail -n 3 | tr '\n' ' ' || true)
timing="(VM $t_vm s, total $t_all s)"

if [ "$qrc" -eq 124 ] || [ "$qrc" -eq 137 ]; then
  cannot_run "timed out after $timeout_s s $timing; the VM was killed${result:+ (after: $result)}"
fi
if [ -n "$setup" ]; then
  cannot_run "setup inside the VM failed: $setup (QEMU exit $qrc) $timing"
fi
case "$qrc:${result#"VCAN-VM-RESULT $nonce "}" in
  1:"PASS rc=0")
    note "PASS: $(basename -- "$script") exited 0 $timing"; exit 0 ;;
  3:FAIL*)
    note "FAIL: $(basename -- "$script") exited ${result##*rc=} $timing"; exit 1 ;;
esac
if [ -z "$result" ]; then
  case "$qrc" in
    0) cannot_run "no marker line: the VM stopped without a verdict (kernel panic or init died?; QEMU exit 0) $timing" ;;
    1|3|5) cannot_run "no marker line although QEMU exited $qrc $timing" ;;
    *) cannot_run "no marker line; QEMU exited $qrc${qerr:+: $qerr} $timing" ;;
  esac
fi
cannot_run "marker and exit code disagree: console says '${result#"VCAN-VM-RESULT $nonce "}', QEMU exited $qrc (expected 1 for PASS, 3 for FAIL) $timing"
