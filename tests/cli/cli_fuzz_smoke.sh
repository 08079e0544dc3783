#!/usr/bin/env bash
# A short run of the command-line fuzzer (tests/fuzz/cli_fuzz.py, which says what it checks):
# 20 s of random command lines from a fixed seed, every subcommand but paper (a whole study),
# without the models of degree >= 200 (slow by design). The long run (an hour or more) is
#   nice -n 19 python3 tests/fuzz/cli_fuzz.py --locus build/dev/bin/locus --seconds 3600 \
#     --timeout 30 --skip paper --seed N --findings findings.jsonl
# Usage: cli_fuzz_smoke.sh path/to/locus
set -u
root="$(cd "$(dirname "$0")/../.." && pwd)"
exec python3 "$root/tests/fuzz/cli_fuzz.py" --locus "$1" --seconds "${LOCUS_CLI_FUZZ_SECONDS:-20}" \
  --timeout 120 --skip paper --seed 1 --smoke --data "${LOCUS_TEST_DATA_DIR:-$root/tests/data}"
