#!/bin/sh
# Runs inside a private mount namespace (unshare -m, as root): a run whose disk fills up while it
# runs, then resumed once space is back. Usage: disk_full.sh VEM SCENE MOUNTPOINT OUT
#   OUT/mount_failed  when no tmpfs can be mounted (the test then skips)
#   OUT/rc1, OUT/err1 the killed-by-full-disk run; OUT/rc2, OUT/err2 the resume; OUT/curve.csv
set -u
VEM=$1; SCENE=$2; M=$3; OUT=$4
mkdir -p "$M" "$OUT"
# 4 MiB: more than the up-front estimate for this scene (positions of 280 cycles of 300
# particles, 2 MB, + 1 MB), less than the whole run writes.
mount -t tmpfs -o size=4M tmpfs "$M" 2> "$OUT/mount_failed" || exit 0
rm -f "$OUT/mount_failed"
"$VEM" run "$SCENE" -o "$M/run" --quiet -j 1 2> "$OUT/err1" &
PID=$!
# Fill the disk once a few checkpoints exist (curve.csv holds header + 40 rows).
n=0
while [ "$(cat "$M/run/curve.csv" 2>/dev/null | wc -l)" -lt 41 ] && [ $n -lt 6000 ]; do sleep 0.02; n=$((n+1)); done
dd if=/dev/zero of="$M/fill" bs=4k 2>/dev/null
wait $PID
echo $? > "$OUT/rc1"
ls "$M/run" > "$OUT/files_after_failure"
rm -f "$M/fill"
"$VEM" run --resume "$M/run" --quiet -j 1 > /dev/null 2> "$OUT/err2"
echo $? > "$OUT/rc2"
cp "$M/run/curve.csv" "$OUT/curve.csv" 2>/dev/null
umount "$M"
exit 0
