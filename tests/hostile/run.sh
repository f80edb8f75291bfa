#!/usr/bin/env bash
# The hostile-case harness: what a new user, a damaged file or a hostile system does
# to the glossprint command. Every case runs under a time limit and must end as its class says:
# an expected exit code (0 ok, 1 usage, 2 bad input, 3 I/O or resource), never a signal, a hang
# or a sanitizer report; a failure's error is one line naming a file or option; no temporary
# file survives (beside the outputs or in $TMPDIR); no input changes.
# usage: run.sh GLOSSPRINT DATA_DIR [--sanitized]
set -u
export G=$1
DATA=$2
SANITIZED=${3:-}
W=$(mktemp -d)
export TMPDIR=$W/tmp
mkdir -p "$TMPDIR" "$W/in" "$W/out"
cleanup() { mountpoint -q "$W/disk" 2>/dev/null && umount "$W/disk"; rm -rf "$W"; }
trap cleanup EXIT

if [ ! -f "$DATA/radiance/sunset.pfm" ]; then
  echo "shared data missing at $DATA"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi

declare -A count ended
total=0
failed=0

# A case: CLASS, the exit codes it may end with (e.g. "0 2"), then the shell command ($G is
# the command). stdin is /dev/null unless the command redirects it.
hostile() {
  local class=$1 allowed=$2 cmd=$3
  # HOSTILE_ONLY=CLASS runs one class, while working on it
  [ -n "${HOSTILE_ONLY:-}" ] && [ "$HOSTILE_ONLY" != "$class" ] && return 0
  total=$((total + 1))
  count[$class]=$(( ${count[$class]:-0} + 1 ))
  local before after rc
  before=$(cd "$W/in" && find . -type f -printf '%p %s %T@\n' | sort | md5sum)
  ( cd "$W/out" && timeout -s KILL 120 bash -c "$cmd" </dev/null >"$W/stdout" 2>"$W/stderr" )
  rc=$?
  after=$(cd "$W/in" && find . -type f -printf '%p %s %T@\n' | sort | md5sum)
  local why=""
  if [ $rc -ge 124 ]; then why="ended by signal or timeout (status $rc)"; fi
  if [ -z "$why" ] && ! [[ " $allowed " == *" $rc "* ]]; then why="exit $rc, expected one of: $allowed"; fi
  if [ -z "$why" ] && grep -q -e "Sanitizer" -e "runtime error" -e "libgomp" "$W/stderr"; then
    why="sanitizer or library report"
  fi
  if [ -z "$why" ] && [ $rc -ne 0 ]; then
    local errors
    errors=$(grep -v -e '^glossprint: warning: ' -e '^glossprint: note: ' "$W/stderr" | grep -c .)
    if [ "$errors" -ne 1 ]; then why="$errors error lines, expected 1"; fi
    if ! grep -v -e '^glossprint: warning: ' -e '^glossprint: note: ' "$W/stderr" | grep -q '^glossprint'; then
      why="${why:+$why; }error line does not start with glossprint"
    fi
  fi
  if [ -z "$why" ] && [ -n "$(find "$W" -name '*.tmp-*' -o -name 'glossprint-*' | grep -v "^$W/in/")" ]; then
    why="temporary left: $(find "$W" -name '*.tmp-*' -o -name 'glossprint-*' | head -1)"
    find "$W" \( -name '*.tmp-*' -o -name 'glossprint-*' \) -delete
  fi
  if [ -z "$why" ] && [ "$before" != "$after" ]; then why="an input changed"; fi
  local key="$class: exit $rc"
  ended[$key]=$(( ${ended[$key]:-0} + 1 ))
  if [ -n "$why" ]; then
    failed=$((failed + 1))
    echo "FAIL [$class] $cmd: $why"
    sed 's/^/    /' "$W/stderr" | head -5
  fi
}

# ---- inputs: small real photographs, and damaged copies of them ----
cp "$DATA/radiance/sunset.pfm" "$W/in/sunset.pfm"
"$G" convert "$DATA/hdri/courtyard.exr" "$W/in/small.exr" --quiet >/dev/null 2>&1
"$G" convert "$DATA/radiance/forest.hdr" "$W/in/forest.hdr" --quiet >/dev/null 2>&1
cp "$DATA/hdri/city.exr" "$W/in/city.exr"
"$G" print "$W/in/sunset.pfm" -o "$W/in/inks.tif" --frames 4 --iterations 1 -q
"$G" gamut virtual --levels 2 -o "$W/in/g.csv"
I=$W/in
O=$W/out

# 1. bad options: every subcommand, every option with a bad value or none
for sub in info convert "gamut virtual" "gamut info $I/g.csv" print eval render report; do
  for opt in --nope -x "--threads 0" "--threads 2000" "--threads x" --threads; do
    hostile options "1" "\$G $sub $opt"
  done
done
for opt in "--frames 0" "--frames 257" "--frames 1.5" "--view-angle 90" "--separation 180" \
  "--half-angle-min -90" "--half-angle-max 1e9" "--light-color 1,1" "--light-color -1,1,1" \
  "--ambient-ratio 1e30" "--ambient-ratio -1" "--ambient-color a,b,c" "--probe ''" \
  "--probe-rotate nan" "--normalize sideways" "--scenario up" "--method best" \
  "--iterations 0" "--iterations 1001" "--bin 0" "--bin 3" "--init max" "--percentile 0" \
  "--percentile 50" "--neighbours 0" "--neighbours 17" "-o ''" "--report ''" "-o $O/ink.png" \
  "-o $I/sunset.pfm" "--report $I/sunset.pfm" "--gamut ''"; do
  hostile options "1" "\$G print $I/sunset.pfm -o $O/p.tif $opt"
done
for opt in "--frame 256" "--frame -1" "--half-angle 90" "--columns 0" "--tile-width 0" \
  "--fps 0" "--quality 101" "--diff-max 0" "-o ''" "-o $O/f%d%d.png" "-o $O/x.bmp" \
  "--contact-sheet $O/x.tif" "-o $I/inks.tif" "-o $I/sunset.pfm --hdr $I/sunset.pfm" \
  "--frame 0 --half-angle 1"; do
  hostile options "1" "\$G render $I/inks.tif $opt"
done
for opt in "--exposure 1e9" "--bits 12" "--format bmp" "--primaries p3" "--half x"; do
  hostile options "1" "\$G convert $I/sunset.pfm $O/c.exr $opt"
done
for opt in "--levels 1" "--levels 33" "--levels 256" "-o ''" "--params"; do
  hostile options "1" "\$G gamut virtual -o $O/g.csv $opt"
done

# 2. damaged and truncated files: info and convert must give 0 or 2, never crash
for f in sunset.pfm small.exr forest.hdr g.csv inks.tif; do
  size=$(stat -c %s "$I/$f")
  for cut in 0 1 2 8 16 64 200 1000 $((size / 3)) $((size / 2)) $((size - 1)); do
    [ "$cut" -ge "$size" ] && continue
    head -c "$cut" "$I/$f" >"$I/cut-$cut-$f"
    # without its last byte a file may still be whole (a CSV's last newline, TIFF padding)
    want=2
    [ "$cut" -eq $((size - 1)) ] && want="0 2"
    case $f in
      g.csv) hostile damaged "$want" "\$G gamut info $I/cut-$cut-$f" ;;
      inks.tif) hostile damaged "$want" "\$G render $I/cut-$cut-$f -o $O/r.png --frame 0" ;;
      *) hostile damaged "$want" "\$G info $I/cut-$cut-$f"
         hostile damaged "$want" "\$G convert $I/cut-$cut-$f $O/x.pfm" ;;
    esac
    rm -f "$I/cut-$cut-$f"
  done
  for at in 3 11 40 100 500 2000; do
    [ "$at" -ge "$size" ] && continue
    cp "$I/$f" "$I/flip-$f"
    printf '\xff\x00\x7f' | dd of="$I/flip-$f" bs=1 seek="$at" conv=notrunc status=none
    case $f in
      g.csv) hostile damaged "0 2" "\$G gamut info $I/flip-$f" ;;
      inks.tif) hostile damaged "0 2" "\$G render $I/flip-$f -o $O/r.png --frame 0" ;;
      *) hostile damaged "0 2" "\$G info $I/flip-$f" ;;
    esac
    rm -f "$I/flip-$f"
  done
done
for f in "$DATA"/openexr-images/Damaged/*; do
  case $f in *.rst) continue ;; esac
  hostile damaged-exr "0 2" "\$G info '$f'"
done
# PIZ data overwritten: OpenEXR calls much of it "out of memory", which is
# damaged input, exit 2, while memory is plentiful
piz=$DATA/openexr-images/TestImages/stripes.exr
if [ -f "$piz" ]; then
  size=$(stat -c %s "$piz")
  for at in $(seq 300 61 $((size - 4))); do
    for pat in '\xff\xff\xff\x7f' '\x00\x00\x00\x00'; do
      cp "$piz" "$I/piz.exr"
      printf "$pat" | dd of="$I/piz.exr" bs=1 seek="$at" conv=notrunc status=none
      hostile damaged-piz "0 2" "\$G info $I/piz.exr"
    done
  done
  rm -f "$I/piz.exr"
fi
printf '[1,2,3,4] trailing' >"$I/exp.json"
hostile damaged "2" "\$G eval $I/inks.tif --hdr $I/sunset.pfm --frames 4 --exposures $I/exp.json"
for body in '{"viewing":{"frames":300}}' '{"viewing":{"frames":NaN}}' \
  '{"gamut":{"levels":[1000,1000,1000,1000]}}' '{"viewing":{"scenario":7}}' '[' '{}x'; do
  printf '%s' "$body" >"$I/r.json"
  hostile damaged "2" "\$G render $I/inks.tif --json $I/r.json -o $O/r.png --frame 0"
done
rm -f "$I/exp.json" "$I/r.json"

# 3. devices, FIFOs, directories, standard streams (device nodes made here, never the real)
mknod "$O/null" c 1 3; mknod "$O/full" c 1 7; mknod "$O/zero" c 1 5; mknod "$O/urandom" c 1 9
mkdir -p "$O/adir"
for fmt in pfm hdr exr png tif; do
  hostile devices "0" "\$G convert $I/sunset.pfm $O/null --format $fmt"
  hostile devices "3" "\$G convert $I/sunset.pfm $O/full --format $fmt"
  hostile devices "3" "\$G convert $I/sunset.pfm $O/adir --format $fmt"
  hostile devices "0" "\$G convert $I/sunset.pfm - --format $fmt | cat >/dev/null"
  hostile devices "3" "\$G convert $I/sunset.pfm - --format $fmt | head -c 10 >/dev/null; exit \${PIPESTATUS[0]}"
done
hostile devices "0" "\$G print $I/sunset.pfm -o $O/null --frames 4 --iterations 1 -q && [ -c $O/null ] && [ ! -e $O/null.json ]"
hostile devices "3" "\$G print $I/sunset.pfm -o $O/full --frames 4 --iterations 1 -q"
hostile devices "0" "\$G render $I/inks.tif -o $O/null --frame 0 >/dev/null 2>&1; \$G render $I/inks.tif -o $O/r.png --frame 0 -o $O/null.png --frame 0; exit 0"
for dev in zero urandom; do
  hostile devices "2" "\$G info $O/$dev"
  hostile devices "2" "\$G print $O/$dev -o p.tif"
  hostile devices "2" "\$G gamut info $O/$dev"
  hostile devices "2" "\$G render $O/$dev -o r.png"
  hostile devices "2" "\$G info - <$O/$dev"
done
hostile devices "3" "\$G info $O/adir"
hostile devices "0" "\$G info - <$I/sunset.pfm"
hostile devices "0" "cat $I/small.exr | \$G info -"
hostile devices "0" "cat $I/forest.hdr | \$G convert - $O/f.pfm"
hostile devices "0" "(printf 'PF\n4 4\n-1\n'; cat /dev/zero) | \$G info - >/dev/null; exit \${PIPESTATUS[1]}"
hostile devices "2" "(head -c 3000 $I/city.exr; cat /dev/zero) | \$G info -"
mkfifo "$O/in.fifo" "$O/out.fifo" "$O/out.png"
hostile devices "3" "\$G info $O/in.fifo"
hostile devices "0" "(cat $I/sunset.pfm > $O/in.fifo &) ; \$G info $O/in.fifo"
hostile devices "0" "\$G convert $I/sunset.pfm $O/out.fifo --format pfm & cat $O/out.fifo >/dev/null; wait \$!"
rm -f "$O/f.pfm"

# 4. full disks: a 200 KB tmpfs where mount works, else RLIMIT_FSIZE
disk=""
if mkdir -p "$W/disk" && mount -t tmpfs -o size=200k tmpfs "$W/disk" 2>/dev/null; then disk=$W/disk; fi
# Leaves about $1 bytes free on the small disk: fill it up, then give back $1.
fill() {
  rm -f "$disk/zz-fill"
  head -c 16M /dev/zero >"$disk/zz-fill" 2>/dev/null
  local full
  full=$(stat -c %s "$disk/zz-fill")
  rm -f "$disk/zz-fill"
  head -c $((full > $1 ? full - $1 : 0)) /dev/zero >"$disk/zz-fill"
}
for fmt in pfm hdr exr png tif; do
  if [ -n "$disk" ]; then
    hostile full-disk "3" "\$G convert $I/sunset.pfm $disk/x.$fmt"
  fi
  [ -n "$disk" ] && rm -f "$disk"/x.*
  hostile full-disk "3" "ulimit -f 20; \$G convert $I/sunset.pfm $O/x.$fmt"
done
if [ -n "$disk" ]; then
  # room for a whole print of sunset (its ink map is about 300 KB) before the disk is filled
  mount -o remount,size=4m "$disk"
  fill 8192
  hostile full-disk "3" "\$G print $I/city.exr -o $disk/c.tif -q --frames 4 --iterations 1"
  rm -f "$disk/zz-fill"
  "$G" print "$I/sunset.pfm" -o "$disk/s.tif" --frames 8 --iterations 1 -q 2>/dev/null
  "$G" render "$disk/s.tif" -o "$disk/f%03d.png" --frame 0
  sum=$(md5sum <"$disk/f000.png")
  # room for one new frame (frame 0's size and a page), not for the second
  fill $(( $(stat -c %s "$disk/f000.png") + 4096 ))
  # frame 0 exists from before: after the failure it is the old one, and no other appeared
  hostile full-disk "3" "\$G render $disk/s.tif -o $disk/f%03d.png --auto-exposure"
  hostile full-disk "0" "[ \$(ls $disk | grep -c '^f') -eq 1 ] && [ \"\$(md5sum <$disk/f000.png)\" = '$sum' ]"
  rm -f "$disk/zz-fill"
fi
hostile full-disk "3" "ulimit -f 40; \$G print $I/city.exr -o $O/c.tif -q --frames 4 --iterations 1"
hostile full-disk "3" "ulimit -f 1; \$G report $I/inks.tif -o $O/r.html"

# 5. signals: the run waits on a FIFO output no one reads, holding its temporaries
set -m
for sig in INT TERM HUP; do
  for sub in "print $I/sunset.pfm -o $O/s.tif --report $O/out.fifo --frames 4 --iterations 1 -q" \
             "render $I/inks.tif -o $O/f%d.png -o $O/out.png"; do
    hostile signals "0" "set -m; \$G $sub & pid=\$!; for i in \$(seq 500); do [ -n \"\$(ls $O $TMPDIR | grep -e tmp- -e glossprint-)\" ] && break; sleep 0.02; done; kill -$sig \$pid; wait \$pid; st=\$?; [ \$st -gt 128 ] && [ ! -e $O/s.tif ] && [ ! -e $O/f0.png ]"
  done
done
set +m

# 6. concurrent runs to one output: they all succeed and the pair left is consistent
"$G" convert "$DATA/hdri/night.exr" "$I/night.pfm" -q
hostile concurrent "0" "for f in sunset night sunset night; do \$G print $I/\$f.pfm -o $O/same.tif --frames 4 --iterations 1 -q & done; wait; \$G eval $O/same.tif --hdr \$(grep -o '\"path\": *\"[^\"]*\"' $O/same.json | head -1 | sed 's/^\"path\": *\"\\(.*\\)\"\$/\\1/') --frames 4 -q >/dev/null"

# 7. separate's settings and odd outputs
for name in All None Cyan Magenta Yellow Black cyan; do
  hostile separate "1" "\$G separate $I/inks.tif -o $O/j.pdf --white-name $name"
done
hostile separate "2" "\$G separate $I/inks.tif -o $O/j.pdf --bleed-mm 100 --dpi 100000"
hostile separate "1" "\$G separate $I/inks.tif -o $O/j.pdf --dpi 1"
ln -s missing/x.pfm "$O/dangling.pfm"
ln -s loop2.pfm "$O/loop1.pfm"
ln -s loop1.pfm "$O/loop2.pfm"
for link in dangling loop1; do
  hostile odd-paths "3" "\$G convert $I/sunset.pfm $O/$link.pfm"
  hostile odd-paths "0" "[ -L $O/$link.pfm ]"
done
rm -f "$O/dangling.pfm" "$O/loop1.pfm" "$O/loop2.pfm"
long=$(printf 'b%.0s' $(seq 241)).pfm
hostile odd-paths "0" "\$G convert $I/sunset.pfm $O/$long -q && [ -f $O/$long ]"
rm -f "$O/$long"
hostile odd-paths "1" "\$G convert $I/sunset.pfm $O/$(printf 'a%.0s' $(seq 5000)).pfm"

# 8. memory limits (not under AddressSanitizer, which cannot run under ulimit -v)
if [ "$SANITIZED" != "--sanitized" ]; then
  for v in 30000 45000 60000 90000 150000; do
    for c in "info $I/city.exr" "convert $I/city.exr $O/m.pfm" \
             "print $I/city.exr -o $O/m.tif -q --frames 4 --iterations 1" \
             "print $I/sunset.pfm -o $O/m.tif -q --threads 64 --frames 4 --iterations 1" \
             "render $I/inks.tif -o $O/m.png --frame 0" "report $I/inks.tif -o $O/m.html" \
             "gamut plot $I/g.csv -o $O/m.png"; do
      hostile memory "0 3" "ulimit -v $v; \$G $c"
    done
  done
fi

# 9. signals at each rename of a commit: SIGTERM injected with strace as rename K of
# a commit is entered is held until the last rename (and the copies into streams) is done, so
# the outputs left are all the new run's: a print's pair renders, a job's report holds the job's
# digest, a frame set is the new set. SIGKILL cannot be held: a mixed set is left, and every
# reader refuses it. Then two runs of two images writing one name at once (class concurrent).
if strace -qq -o /dev/null true 2>/dev/null; then
  # LeakSanitizer cannot run under ptrace
  [ "$SANITIZED" = "--sanitized" ] && export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
  "$G" print "$I/small.exr" -o "$I/inks2.tif" --frames 4 --iterations 1 -q
  # how many renames `glossprint ARGS` makes when nothing stops it
  renames() {
    strace -f -qq -o "$W/renames.log" -e trace=rename "$G" "$@" >/dev/null 2>&1
    grep -c 'rename(' "$W/renames.log"
  }
  # a print's ink map and report belong together (a reader of the pair accepts it)
  pair_ok() { "$G" render "$1" -o "$W/check.png" --frame 0 -q && rm -f "$W/check.png"; }
  # a job's report records the job's SHA-256, and the proof's if it has one
  job_ok() {
    [ "$(sha256sum <"$1" | cut -c1-64)" = "$(grep -o '"job_sha256": "[0-9a-f]*"' "$2" | cut -d'"' -f4)" ]
  }
  # SIGTERM (or another signal) as rename K is entered: `inject SIG K ARGS...`
  inject() {
    local sig=$1 k=$2
    shift 2
    # in a subshell, whose stderr takes the shell's "Killed"
    (strace -f -qq -o /dev/null -e trace=rename -e "inject=rename:signal=$sig:when=$k" "$G" "$@" \
      >/dev/null 2>&1; exit $?) 2>/dev/null
  }
  export -f pair_ok job_ok inject
  export W
  # SIGTERM at each rename of the commit of `glossprint ARGS`, each time after OLD wrote the
  # old set: then CHECK must hold (what is left is the new set, whole)
  at_each_rename() {
    local old=$1 args=$2 check=$3 k
    for k in $(seq 1 "$(renames $args)"); do
      hostile signals-commit "0" "$old && { inject SIGTERM $k $args; [ \$? = 143 ]; } && $check"
    done
  }
  P="print $I/small.exr -o $O/sp.tif --frames 4 --iterations 1 -q"
  old_p="\$G print $I/sunset.pfm -o $O/sp.tif --frames 4 --iterations 1 -q"
  at_each_rename "$old_p" "$P" "pair_ok $O/sp.tif"
  S="separate $I/inks2.tif -o $O/sj.pdf --proof $O/sj.png -q"
  old_s="\$G separate $I/inks.tif -o $O/sj.pdf --proof $O/sj.png -q"
  at_each_rename "$old_s" "$S" "job_ok $O/sj.pdf $O/sj-pdf.json"
  at_each_rename "$old_p --separate $O/sj.pdf" "$P --separate $O/sj.pdf" \
    "pair_ok $O/sp.tif && job_ok $O/sj.pdf $O/sj-pdf.json"
  # a frame set: the new map's frames, as a run that nothing stopped writes them
  mkdir -p "$W/ref"
  "$G" render "$I/inks2.tif" -o "$W/ref/f%d.png" -q
  at_each_rename "\$G render $I/inks.tif -o $O/sf%d.png -q" "render $I/inks2.tif -o $O/sf%d.png -q" \
    "for f in $W/ref/f*.png; do cmp -s \$f $O/s\$(basename \$f) || exit 1; done"
  # a stream is copied after the renames, still under the held signals: SIGTERM at the copy's
  # first write into a FIFO ends the run once its reader has every byte
  "$G" convert "$I/sunset.pfm" "$W/sc-ref.pfm" -q
  mkfifo "$O/sc.fifo"
  hostile signals-commit "0" "cat $O/sc.fifo > $W/sc.pfm & (strace -f -qq -o /dev/null -P $O/sc.fifo -e trace=write -e inject=write:signal=SIGTERM:when=1 \$G convert $I/sunset.pfm $O/sc.fifo --format pfm >/dev/null 2>&1; exit \$?) 2>/dev/null; rc=\$?; wait; [ \$rc = 143 ] && cmp -s $W/sc.pfm $W/sc-ref.pfm"
  rm -f "$O/sc.fifo" "$W/sc.pfm" "$W/sc-ref.pfm"
  # SIGKILL between two renames: a mixed set, temporaries left (removed here), every reader refuses
  for k in 2; do
    hostile signals-commit "2" "$old_p && { inject SIGKILL $k $P; [ \$? = 137 ]; } && rm -f $O/*.tmp-* && \$G render $O/sp.tif -o $O/sk.png --frame 0 2>&1 | grep -q 'not written by one run' && \$G render $O/sp.tif -o $O/sk.png --frame 0"
  done
  for k in 2 3; do
    hostile signals-commit "0" "$old_s && { inject SIGKILL $k $S; [ \$? = 137 ]; } && rm -f $O/*.tmp-* && ! job_ok $O/sj.pdf $O/sj-pdf.json"
  done
  rm -f "$O"/sp.* "$O"/sj* "$O"/sf*.png

  # two prints of two images of two sizes to one name: the first held 2 s after its first rename
  # (strace), the second commits then. Afterwards the pair belongs together, or a reader refuses
  # it; with the folder lock it belongs together.
  "$G" print "$I/sunset.pfm" -o "$O/same2.tif" --frames 4 --iterations 1 -q
  hostile concurrent "0" "ino=\$(stat -c %i $O/same2.tif); strace -f -qq -o /dev/null -e trace=rename -e inject=rename:delay_exit=2000000:when=1 \$G print $I/sunset.pfm -o $O/same2.tif --frames 4 --iterations 1 -q & while [ \"\$(stat -c %i $O/same2.tif)\" = \$ino ]; do sleep 0.01; done; \$G print $I/small.exr -o $O/same2.tif --frames 4 --iterations 1 -q; b=\$?; wait \$!; [ \$? = 0 ] && [ \$b = 0 ] && pair_ok $O/same2.tif"
  # four at once, unforced: whatever order they commit in, the pair is whole or refused
  hostile concurrent "0 2" "for f in sunset.pfm small.exr sunset.pfm small.exr; do \$G print $I/\$f -o $O/same2.tif --frames 4 --iterations 1 -q & done; wait; \$G render $O/same2.tif -o $O/c.png --frame 0 -q"
  rm -f "$O"/same2.* "$O/c.png"

  # a file system without flock (forced: every flock fails with ENOLCK): the commit is made,
  # and a warning says the folder is not locked
  hostile concurrent "0" "strace -f -qq -o /dev/null -e trace=flock -e inject=flock:error=ENOLCK \$G print $I/sunset.pfm -o $O/nl.tif --frames 4 --iterations 1 2>&1 >/dev/null | grep -q 'warning: .*its folder cannot be locked'"
  rm -f "$O"/nl.*
fi

echo
echo "hostile cases: $total, failed: $failed"
for key in $(printf '%s\n' "${!ended[@]}" | sed 's/ /_/g' | sort); do
  k=${key//_/ }
  echo "  $k: ${ended[$k]}"
done
[ "$failed" -eq 0 ]
