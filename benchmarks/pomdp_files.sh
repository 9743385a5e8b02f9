#!/usr/bin/env bash
# Runs abt-bench on every problem file of tests/data/pomdp/VALUES.tsv (the
# files with a known value) and prints a markdown table: the file, |S|, the
# mean discounted return with its standard error, the reference value and the
# return as a share of it.
#
#   benchmarks/pomdp_files.sh [--bench PATH] [--out DIR] [--runs N]
#                             [--time-ms T | --episodes E] [--jobs J]
#                             [FILE...] [-- ABT-BENCH-OPTION...]
#
# FILE: files as VALUES.tsv names them (pomdp/tiger.95.POMDP, ...); default:
# all of them. Options after "--" go to every abt-bench run (--seed 3, say).
# Each file runs with the defaults abt-bench takes from it (abt-bench --list).
#
# The budget: 50 runs of 20 ms of CPU time per step by default. At the files'
# defaults most runs are 90 steps (discount 0.95), aloha.10 (0.999) 1000, so
# the whole set takes about 45 minutes on one core; --jobs 2 runs two files
# at a time (the budget counts each process's CPU time, so a second job on a
# second core does not shorten the first one's steps).
#
# The reference of a file is the row of VALUES.tsv computed by SARSOP (our own
# SARSOP run first, then a SARSOP log shipped with APPL): its bounds on V(b0),
# as VALUES.tsv writes them: "a .. b" converged, "[a, b]" not converged.
# Without one, the first row is shown, marked "recalled": a figure from a
# paper, not re-checked, and often a simulated policy's return rather than
# V(b0). The share is of the middle of the range (of the figure, when it is a
# single number), and left out when that is not positive.
#
# Results (one folder per invocation unless --out says where): <file>.jsonl,
# the JSON lines of abt-bench --json; <file>.txt, its report; results.md, the
# table printed at the end.

set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
data="$root/tests/data/pomdp"
values="$data/VALUES.tsv"

usage() {
  sed -n '2,/^$/p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

die() {
  echo "pomdp_files.sh: $*" >&2
  exit 2
}

bench="${ABT_BENCH:-$root/build/release/benchmarks/abt-bench}"
out=""
runs=50
budget=(--time-ms 20)
jobs=1
files=()
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bench | --out | --runs | --time-ms | --episodes | --jobs)
      [[ $# -ge 2 ]] || die "$1 needs a value"
      case "$1" in
        --bench) bench="$2" ;;
        --out) out="$2" ;;
        --runs) runs="$2" ;;
        --time-ms | --episodes) budget=("$1" "$2") ;;
        --jobs) jobs="$2" ;;
      esac
      shift 2
      ;;
    -h | --help) usage; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) files+=("$1"); shift ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || die "--runs '$runs' is not a whole number >= 1"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs '$jobs' is not a whole number >= 1"
[[ -x "$bench" ]] ||
  die "no abt-bench at '$bench': build it (bash scripts/demo.sh builds build/release)" \
    "or give --bench PATH"
[[ -r "$values" ]] || die "cannot read $values"

# The files of VALUES.tsv, each once, in its order.
mapfile -t known < <(awk -F'\t' 'NR > 1 && $1 != "" && $2 != "" && !seen[$1]++ { print $1 }' \
  "$values")
if [[ ${#files[@]} -eq 0 ]]; then
  files=("${known[@]}")
else
  for f in "${files[@]}"; do
    printf '%s\n' "${known[@]}" | grep -qxF -- "$f" ||
      die "'$f' has no value in VALUES.tsv (known: ${known[*]})"
  done
fi

if [[ -z "$out" ]]; then
  out="$root/build/pomdp-files/$(date -u +%Y-%m-%dT%H-%M-%SZ)"
fi
mkdir -p "$out"

# The reference of file $1: "value<TAB>middle<TAB>kind", kind "SARSOP" or
# "recalled" (see the header).
reference() {
  awk -F'\t' -v file="$1" '
    function middle(v,   s, parts) {
      s = v
      gsub(/[][,]/, " ", s)
      sub(/\.\./, " ", s)
      if (split(s, parts, " ") == 2) return (parts[1] + parts[2]) / 2
      return s + 0
    }
    NR > 1 && $1 == file {
      if (own == "" && $4 ~ /^APPL SARSOP/) own = $2
      if (shipped == "" && tolower($4) ~ /sarsop/ && tolower($5) !~ /recalled/) shipped = $2
      if (first == "") first = $2
    }
    END {
      if (own != "") printf "%s\t%.10g\tSARSOP\n", own, middle(own)
      else if (shipped != "") printf "%s\t%.10g\tSARSOP\n", shipped, middle(shipped)
      else if (first != "") printf "%s\t%.10g\trecalled\n", first, middle(first)
    }' "$values"
}

# A name for file $1's results: pomdp/tiger.95.POMDP -> pomdp_tiger.95.POMDP.
stem() { printf '%s' "${1//\//_}"; }

run_one() {
  local file="$1" name
  name="$(stem "$file")"
  rm -f "$out/$name.jsonl"
  if "$bench" --problem file --file "$data/$file" --runs "$runs" "${budget[@]}" --no-progress \
      --json "$out/$name.jsonl" "${extra[@]}" >"$out/$name.txt" 2>"$out/$name.err"; then
    echo "done: $file" >&2
  else
    echo "FAILED: $file (exit $?; see $out/$name.err)" >&2
  fi
}

settings="--runs $runs ${budget[*]}${extra[*]:+ ${extra[*]}}"
echo "abt-bench: $bench" >&2
echo "budget: $settings; results in $out" >&2
running=0
for f in "${files[@]}"; do
  if [[ "$jobs" -le 1 ]]; then
    run_one "$f"
  else
    run_one "$f" &
    running=$((running + 1))
    if [[ "$running" -ge "$jobs" ]]; then
      wait -n || true
      running=$((running - 1))
    fi
  fi
done
wait

# The summary of the JSON lines $1: "states<TAB>runs<TAB>mean<TAB>standard error".
summarize() {
  awk '
    function number_after(key,   at, rest) {
      at = index($0, "\"" key "\":")
      if (at == 0) return ""
      rest = substr($0, at + length(key) + 3)
      match(rest, /^-?[0-9.eE+-]+/)
      return substr(rest, RSTART, RLENGTH)
    }
    {
      x = number_after("discounted_return")
      if (x == "") next
      n++
      sum += x
      sq[n] = x + 0
      if (states == "") states = number_after("states")
      if (states == "") states = "?"
    }
    END {
      if (n == 0) exit
      mean = sum / n
      ss = 0
      for (i = 1; i <= n; i++) ss += (sq[i] - mean) ^ 2
      se = n > 1 ? sqrt(ss / (n - 1)) / sqrt(n) : "n/a"
      printf "%s\t%d\t%.10g\t%s\n", states, n, mean, se
    }' "$1"
}

{
  echo "abt-bench on the files of tests/data/pomdp/VALUES.tsv: $settings"
  echo "(each file at the defaults abt-bench takes from it; $("$bench" --version | tr -d '\n'))"
  echo
  echo "| file | \\|S\\| | discounted return (mean ± SE) | reference V(b0) | return / reference |"
  echo "|---|---:|---:|---|---:|"
  for f in "${files[@]}"; do
    name="$(stem "$f")"
    ref="" middle="" kind=""
    IFS=$'\t' read -r ref middle kind < <(reference "$f") || true
    shown="$ref"
    [[ "$kind" == "recalled" ]] && shown="$ref (recalled, not V(b0))"
    summary=""
    [[ -s "$out/$name.jsonl" ]] && summary="$(summarize "$out/$name.jsonl")"
    if [[ -z "$summary" ]]; then
      echo "| $f | | failed (see $name.err) | $shown | |"
      continue
    fi
    IFS=$'\t' read -r states n mean se <<<"$summary"
    awk -v f="$f" -v states="$states" -v n="$n" -v mean="$mean" -v se="$se" -v shown="$shown" \
        -v middle="$middle" -v runs="$runs" 'BEGIN {
      ret = (se == "n/a") ? sprintf("%.3f ± n/a", mean) : sprintf("%.3f ± %.3f", mean, se)
      if (n + 0 < runs + 0) ret = ret " (" n " of " runs " runs)"
      share = (middle + 0 > 0) ? sprintf("%.1f%%", 100 * mean / middle) : ""
      printf "| %s | %s | %s | %s | %s |\n", f, states, ret, shown, share
    }'
  done
  echo
  echo "Reference: SARSOP's bounds on V(b0) from VALUES.tsv (\"a .. b\" converged, \"[a, b]\" not);"
  echo "the share is of the middle of the range. \"recalled\": a paper's figure, not re-checked."
  # What abt-bench said on stderr: the files' warnings (a cost file negated,
  # rows renormalised) and the errors of the runs that failed.
  said=""
  for f in "${files[@]}"; do
    err="$out/$(stem "$f").err"
    [[ -s "$err" ]] && said+="$(sed "s|^|- $f: |" "$err")"$'\n'
  done
  if [[ -n "$said" ]]; then
    echo
    echo "abt-bench's messages:"
    echo
    printf '%s' "$said"
  fi
} | tee "$out/results.md"

failed=0
for f in "${files[@]}"; do
  [[ -s "$out/$(stem "$f").jsonl" ]] || failed=$((failed + 1))
done
if [[ "$failed" -gt 0 ]]; then
  echo "pomdp_files.sh: $failed of ${#files[@]} files failed" >&2
  exit 1
fi
