#!/usr/bin/env bash
# The 48 MP separation's cost on 1 and 2 threads, PDF against TIFF, on a realistic ink map:
#   bench/separate_threads.sh MAP.tif [ROUNDS] [OUT_DIR]
# MAP is the realistic map of bench/RESULTS.md ("On a realistic 48 MP map"). Each round runs
# `glossprint separate MAP -o JOB.pdf|JOB.tif -q` once for each job and OMP_NUM_THREADS 1 and 2,
# the four alternating, under GNU time; then prints, for each, the medians over the rounds of
# the wall time, the CPU time (user + system; each round's beside it) and the peak RSS, and the
# file's size. ROUNDS
# is 3 by default; OUT_DIR (default a temporary folder, removed) keeps the files and times.
# Compare the CPU time: other sessions' load on a shared machine disturbs the wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
gp=${GP:-build/glossprint}
map=${1:?usage: bench/separate_threads.sh MAP.tif [ROUNDS] [OUT_DIR]}
rounds=${2:-3}
if [ -n "${3:-}" ]; then
  out=$3
  mkdir -p "$out"
else
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
[ -x "$gp" ] || { echo "separate_threads: $gp is not built" >&2; exit 1; }

for r in $(seq 1 "$rounds"); do
  for job in pdf tif; do
    for t in 1 2; do
      OMP_NUM_THREADS=$t /usr/bin/time -f '%e %U %S %M' -o "$out/time" \
        "$gp" separate "$map" -o "$out/job-$t.$job" -q
      read -r wall user sys rss < "$out/time"
      echo "$job $t $wall $user $sys $rss $(stat -c %s "$out/job-$t.$job")" >> "$out/runs"
      echo "round $r: $job on $t threads: $wall s wall, $user + $sys s CPU, $rss KiB" >&2
    done
  done
  echo "round $r: load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
done
# the image streams of the two PDFs (the files differ in their dates, ids and titles)
python3 - "$out/job-1.pdf" "$out/job-2.pdf" >&2 <<'PY'
import sys
def image(path):
    d = open(path, "rb").read()
    s = d.index(b"stream\n", d.index(b"/Subtype /Image")) + 7
    return d[s:d.index(b"\nendstream", s)]
same = image(sys.argv[1]) == image(sys.argv[2])
print("separate_threads: the PDF's image stream is", "the same" if same else "NOT the same",
      "on 1 and 2 threads")
PY

echo "| job | threads | wall (median) | CPU user+sys (median) | peak RSS (median) | file |"
echo "|---|---|---|---|---|---|"
for job in pdf tif; do
  for t in 1 2; do
    awk -v j="$job" -v t="$t" '$1 == j && $2 == t { print $3, $4 + $5, $6 / 1024, $7 }' \
      "$out/runs" > "$out/sel"
    n=$(wc -l < "$out/sel")
    mid=$(( (n + 1) / 2 ))
    wall=$(cut -d' ' -f1 "$out/sel" | sort -n | sed -n "${mid}p")
    cpu=$(cut -d' ' -f2 "$out/sel" | sort -n | sed -n "${mid}p")
    rss=$(cut -d' ' -f3 "$out/sel" | sort -n | sed -n "${mid}p")
    size=$(cut -d' ' -f4 "$out/sel" | sort -n | sed -n "${mid}p")
    all=$(cut -d' ' -f2 "$out/sel" | tr '\n' ' ')
    printf "| %s | %s | %.2f s | %.2f s (%s) | %.1f MiB | %s bytes |\n" \
      "$(echo "$job" | tr a-z A-Z | sed 's/TIF/TIFF/')" "$t" "$wall" "$cpu" "${all% }" "$rss" "$size"
  done
done
