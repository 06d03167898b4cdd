#!/usr/bin/env bash
# Mutation testing with mutmut (pinned in the `dev` extra: pip install -e '.[dev]') of the modules the soundness
# claims rest on, one module at a time, each with its own tests, in a scratch copy of the tree (the worktree is
# never touched). Prints the score per module and lists the surviving mutants.
#
#   tools/mutation.sh                                  # every module below (hours on two cores)
#   tools/mutation.sh toolkit/fleet/stages/collisions.py      # one module (collisions: about 5 minutes)
#   JOBS=2 PYTHON=.venv/bin/python tools/mutation.sh toolkit/paths/profiles/limits.py
#
# Environment: PYTHON (default: python), JOBS (mutmut --max-children, default 1), KEEP=1 keeps the scratch copy.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON="$(command -v "${PYTHON:-python}")"  # absolute: the runs below cd into a scratch copy
PYTHON="$(cd "$(dirname "$PYTHON")" && pwd)/$(basename "$PYTHON")"
MUTMUT="$(dirname "$PYTHON")/mutmut"
[ -x "$MUTMUT" ] || MUTMUT="mutmut"
JOBS="${JOBS:-1}"

declare -A TESTS=(
  [toolkit/verify/safety.py]="tests/test_safety.py tests/test_planned.py tests/test_sampling.py tests/test_certificate_oracle.py"
  [toolkit/fleet/planning/planned.py]="tests/test_planned.py tests/test_safety.py tests/test_ordering.py tests/test_certificate_oracle.py"
  [toolkit/fleet/planning/zones.py]="tests/test_zones.py tests/test_planned.py tests/test_certificate_oracle.py"
  [toolkit/fleet/planning/ordering.py]="tests/test_ordering.py"
  [toolkit/fleet/stages/collisions.py]="tests/test_collisions.py tests/test_fleet.py tests/test_loop.py"
  [toolkit/verify/sampling.py]="tests/test_sampling.py"
  [toolkit/verify/sampling_fleet.py]="tests/test_sampling.py"
  [toolkit/fleet/stages/coordination.py]="tests/test_coordination.py tests/test_fleet.py"
  [derivations/engine/claim.py]="tests/test_derivations.py tests/test_side_conditions.py"
  [derivations/engine/forms.py]="tests/test_derivations.py tests/test_side_conditions.py"
  [derivations/theorem1/candidate.py]="tests/test_side_conditions.py tests/test_lyapunov.py tests/test_redteam_v19.py"
  [derivations/theorem1/closed_loop.py]="tests/test_side_conditions.py tests/test_lyapunov.py tests/test_redteam_v19.py"
  [derivations/theorem1/dissipation.py]="tests/test_side_conditions.py tests/test_lyapunov.py tests/test_redteam_v19.py"
  [derivations/theorem1/convergence.py]="tests/test_side_conditions.py tests/test_lyapunov.py tests/test_redteam_v19.py"
  [toolkit/paths/profiles/limits.py]="tests/test_profiles.py"
)
ORDER=(toolkit/paths/profiles/limits.py toolkit/fleet/stages/collisions.py toolkit/verify/sampling.py
       toolkit/verify/sampling_fleet.py toolkit/fleet/stages/coordination.py derivations/engine/claim.py derivations/engine/forms.py
       derivations/theorem1/candidate.py derivations/theorem1/closed_loop.py derivations/theorem1/dissipation.py
       derivations/theorem1/convergence.py
       toolkit/verify/safety.py toolkit/fleet/planning/planned.py toolkit/fleet/planning/zones.py toolkit/fleet/planning/ordering.py)
MODULES=("$@")
[ ${#MODULES[@]} -eq 0 ] && MODULES=("${ORDER[@]}")

for mod in "${MODULES[@]}"; do
  tests="${TESTS[$mod]:-}"
  if [ -z "$tests" ]; then echo "mutation.sh: no tests listed for $mod (known: ${ORDER[*]})" >&2; exit 2; fi
  work="$(mktemp -d "${TMPDIR:-/tmp}/cftc-mutation.XXXXXX")"
  cp -r "$ROOT/toolkit" "$ROOT/derivations" "$ROOT/tests" "$ROOT/pyproject.toml" "$work/"
  find "$work" -name __pycache__ -prune -exec rm -rf {} +
  # This module only, and only its tests.
  "$PYTHON" - "$work/pyproject.toml" "$mod" $tests <<'PY'
import re, sys
path, mod, tests = sys.argv[1], sys.argv[2], sys.argv[3:]
text = open(path).read()
head = text[: text.index("[tool.mutmut]")]
table = (
    "[tool.mutmut]\nsource_paths = [\"toolkit\", \"derivations\"]\n"
    f"only_mutate = [\"{mod}\"]\n"
    "pytest_add_cli_args = [\"-p\", \"no:cacheprovider\", \"-q\", \"-x\"]\n"
    "pytest_add_cli_args_test_selection = [" + ", ".join(f'"{t}"' for t in tests) + "]\n"
)
open(path, "w").write(head + table)
PY
  mkdir -p "$work/mutants"  # before mutmut starts: a PYTHONPATH entry missing at start-up is cached as absent
  echo "== $mod ($tests) in $work"
  start=$(date +%s)
  (cd "$work" && PYTHONPATH="$work/mutants" "$MUTMUT" run --max-children "$JOBS" >"$work/run.log" 2>&1) || {
    echo "mutmut run failed for $mod; see $work/run.log" >&2; tail -20 "$work/run.log" >&2; exit 1; }
  (cd "$work" && "$MUTMUT" results --all true >"$work/results.txt" 2>&1) || true
  "$PYTHON" - "$work/results.txt" "$mod" "$(( $(date +%s) - start ))" <<'PY'
import collections, sys
lines = [l.strip() for l in open(sys.argv[1]) if ":" in l]
status = collections.Counter(l.rsplit(":", 1)[1].strip() for l in lines)
killed = status.get("killed", 0) + status.get("timeout", 0)
alive = {"survived", "no tests", "suspicious"}  # a mutant no test runs is not killed
missed = sum(status.get(s, 0) for s in alive)
scored = killed + missed
score = 100.0 * killed / scored if scored else float("nan")
print(f"{sys.argv[2]}: {killed} killed, {missed} not killed (survived or no test) of {sum(status.values())} "
      f"mutants ({dict(status)}); score {score:.1f} %; {sys.argv[3]} s")
for l in lines:
    name, st = l.rsplit(":", 1)
    if st.strip() in alive:
        print(f"  {st.strip()}: {name}")
PY
  [ "${KEEP:-0}" = 1 ] || rm -rf "$work"
done
