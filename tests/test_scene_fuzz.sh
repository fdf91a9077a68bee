#!/usr/bin/env bash
# Mutated scene files through `granseg info`: every one must either load (exit 0) or be refused
# with a message (exit 2, or 1 for an error that is not the scene's), never crash (a signal),
# hang (5 s) or exit with another code. The corpus is fixed: mutations of every scene in
# paper_params/ and tests/data/, drawn from a seeded generator, so a failure is the same file
# every time; GRANSEG_FUZZ_SEED=N draws another corpus, GRANSEG_FUZZ_COUNT how many per scene.
# usage: test_scene_fuzz.sh GRANSEG SOURCE_DIR
set -euo pipefail
granseg=$1; source=$2
seed=${GRANSEG_FUZZ_SEED:-1}; per_scene=${GRANSEG_FUZZ_COUNT:-16}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Scenes extend others by relative paths: the mutants sit beside copies of them, in the same tree.
mkdir -p "$work/paper_params" "$work/tests/data/hostile"
cp "$source"/paper_params/*.toml "$work/paper_params/"
cp "$source"/tests/data/*.toml "$work/tests/data/"
cp "$source"/tests/data/hostile/*.toml "$work/tests/data/hostile/"
rm -f "$work/paper_params/figures.toml" "$work/paper_params/claims.toml" "$work/paper_params/outcomes.toml"

# One mutation of a scene file, chosen by the generator: a number replaced by an extreme, a line
# deleted or doubled, a key renamed, a value turned into another type, the file cut short, bytes
# of garbage inserted, an extends pointed elsewhere, a table header nested thousands deep, an
# integer beyond 2^53, a NUL inside a string, a key of thousands of characters.
mutate() {  # FILE SEED
  awk -v seed="$2" '
    BEGIN { srand(seed); n = 0 }
    { line[++n] = $0 }
    END {
      split("0|-1|1e308|-1e308|5e-324|nan|inf|-inf|1e20|2147483648|9223372036854775807|1e-300|\"text\"|true|[1, 2]|{ a = 1 }", extreme, "|")
      kind = int(rand() * 12); k = 1 + int(rand() * n)
      for (i = 1; i <= n; i++) {
        l = line[i]
        if (i == k) {
          if (kind == 0 && l ~ /= /) { sub(/= .*/, "= " extreme[1 + int(rand() * 16)], l) }
          else if (kind == 1) { continue }
          else if (kind == 2) { print l }
          else if (kind == 3 && l ~ /^[a-z_]+ *=/) { sub(/^[a-z_]+/, "bogus_key", l) }
          else if (kind == 4 && l ~ /^\[/) { l = "[" substr("abcdefghij", 1 + int(rand() * 9), 2) "]" }
          else if (kind == 5) { print substr(l, 1, int(rand() * length(l))); exit }
          else if (kind == 6) { l = l "\x01\xff=[" }
          else if (kind == 7) { l = "extends = \"" (rand() < 0.5 ? "." : "missing.toml") "\"" }
          else if (kind == 8) { l = "["; for (d = 0; d < 3000; d++) l = l "a."; l = l "a]" }
          else if (kind == 9 && l ~ /= /) { sub(/= .*/, "= 9007199254740993", l) }
          else if (kind == 10 && l ~ /"/) { sub(/"/, "\"\\u0000", l) }
          else if (kind == 11) { key = ""; for (d = 0; d < 5000; d++) key = key "k"; l = key " = 1" }
        }
        print l
      }
    }' "$1"
}

count=0; refused=0; loaded=0
# judge FILE: loaded (0) or refused with a short message (1, 2); never a crash, a hang or another code.
judge() {
  set +e
  timeout 5 "$granseg" info "$1" > "$work/out" 2> "$work/err"; rc=$?
  set -e
  case $rc in
    0) loaded=$((loaded + 1)) ;;
    1|2) refused=$((refused + 1))
         [ -s "$work/err" ] && grep -q "granseg: error:" "$work/err" || fail "$1: exit $rc without a message"
         [ "$(wc -c < "$work/err")" -lt 2000 ] || fail "$1: a message of $(wc -c < "$work/err") bytes" ;;
    124) fail "$(basename "$1") (seed $seed): no answer within 5 s: $(head -c 300 "$1")" ;;
    *) fail "$(basename "$1"): exit code $rc (a crash or an undocumented code; seed $seed): $(head -c 500 "$work/err")" ;;
  esac
}
# The fixed cases first, as they are (each once crashed, hung or was misread).
for scene in "$work"/tests/data/hostile/*.toml; do judge "$scene"; count=$((count + 1)); done
for scene in "$work"/paper_params/*.toml "$work"/tests/data/*.toml "$work"/tests/data/hostile/*.toml; do
  for ((m = 0; m < per_scene; m++)); do
    mutant="$(dirname "$scene")/mutant_$(basename "$scene" .toml)_$m.toml"
    mutate "$scene" $((seed * 100003 + count)) > "$mutant"
    judge "$mutant"
    count=$((count + 1))
    rm -f "$mutant"
  done
done
echo "$count mutants (seed $seed): $loaded loaded, $refused refused with a message"
echo "1 passed, 0 failed"
